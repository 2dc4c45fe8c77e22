/* zrak's OpenCL program: the shared layouts, the library, then the stages.
 * Expanded into one source at build time (host/cl/kernel_source.h). */
/* Host and device then do the same IEEE arithmetic (no mul+add fused behind our back; the
 * host asks for correctly rounded division where the device offers it), so the device agrees
 * with the host reference bit for bit where its arithmetic is IEEE-exact (PoCL is). */
#pragma OPENCL FP_CONTRACT OFF

/* Rays per work item in the traversal stages: set by the host per device (host/cl/context.cpp). */
#ifndef ZK_PACKET_WIDTH
#define ZK_PACKET_WIDTH 1
#endif

#include "shared/zrak_shared.h"

#include "lib/math.cl"
#include "lib/accumulate.cl"
#include "lib/intersect_triangle.cl"
#include "lib/intersect_sphere.cl"
#include "lib/kdtree_traverse.cl"
#include "lib/kdtree_traverse_packet.cl"
#include "lib/instance.cl"
#include "lib/texture.cl"
#include "lib/material.cl"
#include "lib/rng.cl"
#include "lib/nonopaque.cl"

#include "stages/reorder_rays.cl"
#include "stages/intersect_closest.cl"
#include "stages/intersect_any.cl"
#include "stages/intersect_nonopaque.cl"
#include "stages/generate_camera_rays.cl"
#include "stages/shade_surface.cl"
#include "stages/accumulate.cl"
#include "stages/resolve.cl"

/* Kernels only the [cl] tests launch: the layout probe (every shared struct as this device's
 * compiler lays it out), texture sampling and material evaluation against their host
 * references. They live in the production program on purpose: the tests then check the very
 * binary the renderer runs (same options, same cache entry), not a second build of the same
 * functions. They cost a few kernel entry points and well under 1 % of the build time. */
#include "tests/probe_layout.cl"
#include "tests/sample_textures.cl"
#include "tests/evaluate_materials.cl"
#include "tests/add_sums.cl"

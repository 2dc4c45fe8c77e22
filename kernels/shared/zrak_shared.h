/* zrak_shared.h — THE one header read by both the C++ host and the OpenCL C kernels.
 *
 * Every struct that crosses to the device is defined here, once, and named Dev….
 * Rules (docs/architecture.md, "Device records"): no float3, bool, size_t, pointers, bit-fields
 * or enum-typed fields; padding is a named field; every field carries its byte offset. The host
 * checks size, alignment and every offset with static_assert (host/device/layout_check.cpp);
 * the device writes the same numbers from the `probe_layout` kernel and a [cl] test compares
 * them.
 */
#ifndef ZRAK_SHARED_H
#define ZRAK_SHARED_H

#ifdef __OPENCL_C_VERSION__
typedef uint zk_u32;
typedef int zk_i32;
typedef float zk_f32;
typedef float4 zk_f4;
#define ZK_INLINE inline
#define ZK_AS_FLOAT(u) as_float(u)
#define ZK_AS_U32(f) as_uint(f)
#else
#include <cstdint>
#include <cstring>
typedef uint32_t zk_u32;
typedef int32_t zk_i32;
typedef float zk_f32;
/* Matches OpenCL's float4: 16 bytes, 16-byte aligned. */
struct alignas(16) zk_f4 {
  float x, y, z, w;
};
#define ZK_INLINE inline
static inline float zk_as_float_(zk_u32 u) {
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}
static inline zk_u32 zk_as_u32_(float f) {
  zk_u32 u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}
#define ZK_AS_FLOAT(u) zk_as_float_(u)
#define ZK_AS_U32(f) zk_as_u32_(f)
#endif

/* The deepest kd-tree the builder may make; the device traversal stack has this many
 * entries. The builder asserts it (host/accel/kdtree_builder.cpp). */
#define ZK_KD_MAX_DEPTH 48
/* The ray sort (stages/reorder_rays.cl): rays per block, and the keys: the direction's octant
 * above a Morton cell of the origin on a 2^ZK_RAY_SORT_CELL_BITS grid per axis. */
#define ZK_RAY_SORT_BLOCK 256u
#ifndef ZK_RAY_SORT_CELL_BITS
#define ZK_RAY_SORT_CELL_BITS 1
#endif
#define ZK_RAY_SORT_BINS (8u << (3 * ZK_RAY_SORT_CELL_BITS))

/* Primitive id of a ray that hit nothing. */
#define ZK_MISS 0xFFFFFFFFu

/* ---------------------------------------------------------------------------------------
 * kd-tree node, 8 bytes (pbrt's layout).
 *   interior: word0 = split position (float bits); word1 = axis (bits 0-1: 0 x, 1 y, 2 z)
 *             | index of the child above the split << 2. The child below is this node + 1.
 *   leaf:     word0 = offset of the first entry in the leaf primitive-index list;
 *             word1 = 3 | primitive count << 2.
 * Decode only with the zk_node_* helpers below.
 * ------------------------------------------------------------------------------------- */
typedef struct DevKdNode {
  zk_u32 word0; /* offset 0 */
  zk_u32 word1; /* offset 4 */
} DevKdNode;  /* total: 8 bytes */

#define ZK_NODE_LEAF 3u

static ZK_INLINE zk_u32 zk_node_axis(DevKdNode n) { return n.word1 & 3u; }
static ZK_INLINE int zk_node_is_leaf(DevKdNode n) { return (n.word1 & 3u) == ZK_NODE_LEAF; }
static ZK_INLINE zk_f32 zk_node_split(DevKdNode n) { return ZK_AS_FLOAT(n.word0); }
static ZK_INLINE zk_u32 zk_node_above_child(DevKdNode n) { return n.word1 >> 2; }
static ZK_INLINE zk_u32 zk_node_prim_count(DevKdNode n) { return n.word1 >> 2; }
static ZK_INLINE zk_u32 zk_node_prim_offset(DevKdNode n) { return n.word0; }

static ZK_INLINE DevKdNode zk_make_interior(zk_u32 axis, zk_f32 split, zk_u32 above_child) {
  DevKdNode n;
  n.word0 = ZK_AS_U32(split);
  n.word1 = axis | (above_child << 2);
  return n;
}
static ZK_INLINE DevKdNode zk_make_leaf(zk_u32 prim_offset, zk_u32 prim_count) {
  DevKdNode n;
  n.word0 = prim_offset;
  n.word1 = ZK_NODE_LEAF | (prim_count << 2);
  return n;
}

/* ---------------------------------------------------------------------------------------
 * A primitive the kd-tree holds, 48 bytes: a triangle as Wald's precomputed record (Wald
 * 2004, §7.1), or a sphere. The kind is in n.w (as uint bits):
 *   k = 0, 1, 2  a triangle; k is the dominant axis of its normal, u = (k+1)%3, v = (k+2)%3.
 *                With the hit point projected to (hu, hv):
 *     t     = (n_d - o[k] - n_u*o[u] - n_v*o[v]) / (d[k] + n_u*d[u] + n_v*d[v])
 *     beta  = hu*b_u + hv*b_v + b_d     (weight of vertex 1, Embree's u)
 *     gamma = hu*c_u + hv*c_v + c_d     (weight of vertex 2, Embree's v)
 *   k = 3        a degenerate triangle: never hit.
 *   k = 4        a sphere: n.xyz = centre, b.x = radius, b.y = radius²; hits report u = v = 0.
 * Primitive ids: a mesh's triangles first (0 … T-1), then its spheres (T …). The device reads
 * the records in leaf order (one per leaf entry, host/device/flatten.h) with the id in b.w.
 * ------------------------------------------------------------------------------------- */
#define ZK_PRIM_DEGENERATE 3u
#define ZK_PRIM_SPHERE 4u

typedef struct DevPrimitive {
  zk_f4 n; /* offset  0: triangle n_u, n_v, n_d | sphere centre; kind k (as uint bits) */
  zk_f4 b; /* offset 16: triangle b_u, b_v, b_d | sphere radius, radius², 0; primitive id (uint bits) */
  zk_f4 c; /* offset 32: triangle c_u, c_v, c_d | sphere 0, 0, 0; pad */
} DevPrimitive; /* total: 48 bytes */

/* ---------------------------------------------------------------------------------------
 * Ray and hit records: exactly the records of `zrak trace`'s RAYS.bin and HITS.bin.
 * ------------------------------------------------------------------------------------- */
typedef struct DevRay {
  zk_f4 org_tmin; /* offset  0: origin xyz, tmin */
  zk_f4 dir_tmax; /* offset 16: direction xyz (need not be unit), tmax */
} DevRay;         /* total: 32 bytes */

typedef struct DevHit {
  zk_f32 t;  /* offset  0: ray parameter of the closest hit */
  zk_u32 id; /* offset  4: primitive id, ZK_MISS when nothing was hit */
  zk_f32 u;  /* offset  8: barycentric weight of vertex 1 */
  zk_f32 v;  /* offset 12: barycentric weight of vertex 2 */
} DevHit;    /* total: 16 bytes */

/* Whether a hit (t, id), found with t <= best_t, replaces the closest so far (best_t,
 * best_id): nearer, or as near with a lower id (a miss has the highest). Every traversal —
 * one ray, packets, the top level, the host references — breaks ties so, which makes the
 * closest hit a function of the ray alone, not of the order leaves, primitives or instances
 * were visited in (a packet visits in an order its other rays decide). */
static ZK_INLINE int zk_closer(zk_f32 t, zk_u32 id, zk_f32 best_t, zk_u32 best_id) {
  return t < best_t || id < best_id;
}

/* ---------------------------------------------------------------------------------------
 * A texture in the one texel buffer (linear float, rows top to bottom, `channels` floats a
 * texel), its mip levels right after level 0, each level's sizes half the previous one's
 * (rounded down, never below 1). Sampled in code, trilinear, by kernels/lib/texture.cl (host
 * reference: host/scene/texture.cpp, sample_trilinear): no OpenCL images, so PoCL and GPUs agree.
 * ------------------------------------------------------------------------------------- */
#define ZK_WRAP_REPEAT 0u
#define ZK_WRAP_CLAMP 1u
#define ZK_WRAP_MIRROR 2u

typedef struct DevTexture {
  zk_u32 offset;   /* offset  0: index of the first float in the texel buffer */
  zk_u32 width;    /* offset  4 */
  zk_u32 height;   /* offset  8 */
  zk_u32 channels; /* offset 12: 1 (greyscale) or 3 (RGB) */
  zk_u32 wrap;     /* offset 16: ZK_WRAP_* */
  zk_u32 levels;   /* offset 20: mip levels, level 0 included (1: no mips) */
  zk_u32 pad1;     /* offset 24 */
  zk_u32 pad2;     /* offset 28 */
} DevTexture;      /* total: 32 bytes */

/* ---------------------------------------------------------------------------------------
 * A material parameter (docs/architecture.md, "Shading model"):
 * constant × texture(uv · scale + offset), the texture optional. RGB parameters use value.xyz; scalar ones value.x (an RGB
 * texture's mean scales it). Evaluated by kernels/lib/material.cl; host reference
 * host/scene/material.cpp.
 * ------------------------------------------------------------------------------------- */
#define ZK_NO_TEXTURE 0xFFFFFFFFu

typedef struct DevMaterialParam {
  zk_f4 value;    /* offset  0: the constant: rgb (scalar in x), w = pad. ("constant" is an OpenCL keyword) */
  zk_f4 uv;       /* offset 16: scale u, scale v, offset u, offset v */
  zk_u32 texture; /* offset 32: index into the DevTexture array, or ZK_NO_TEXTURE */
  zk_f32 rotation; /* offset 36: texture-coordinate rotation, radians (KHR_texture_transform) */
  zk_f32 rotation_cos; /* offset 40: cos(rotation), computed on the host (no trigonometry per sample, */
  zk_f32 rotation_sin; /* offset 44: sin(rotation)  and the host reference's values bit for bit) */
} DevMaterialParam; /* total: 48 bytes */

typedef struct DevMaterial {
  DevMaterialParam color;      /* offset   0: C, RGB */
  DevMaterialParam kd;         /* offset  48 */
  DevMaterialParam ks;         /* offset  96 */
  DevMaterialParam shininess;  /* offset 144 */
  DevMaterialParam kr;         /* offset 192 */
  DevMaterialParam gloss;      /* offset 240: cone half-angle, radians */
  DevMaterialParam kt;         /* offset 288 */
  DevMaterialParam ior;        /* offset 336 */
  DevMaterialParam absorption; /* offset 384: σ, RGB */
  DevMaterialParam emission;   /* offset 432: RGB light the surface gives off itself (0: none) */
  DevMaterialParam occlusion;  /* offset 480: scalar, multiplies the ambient term (1: none) */
  DevMaterialParam normal_map; /* offset 528: tangent-space normal map (texture; value.x = scale), or ZK_NO_TEXTURE */
  DevMaterialParam alpha;      /* offset 576: scalar coverage (glTF base colour alpha) */
  zk_u32 alpha_mode;           /* offset 624: ZK_ALPHA_* */
  zk_f32 alpha_cutoff;         /* offset 628: ZK_ALPHA_MASK: a hit with alpha below this is no hit */
  zk_u32 flags;                /* offset 632: bits for what the kernels may skip (0 until a stage uses them) */
  zk_u32 pad0;                 /* offset 636 */
} DevMaterial;                 /* total: 640 bytes */

#define ZK_ALPHA_OPAQUE 0u
#define ZK_ALPHA_MASK 1u
#define ZK_ALPHA_BLEND 2u

/* Bounds of a tree, passed to the traversal kernels. */
typedef struct DevKdInfo {
  zk_f4 bounds_min; /* offset  0: xyz, w = pad */
  zk_f4 bounds_max; /* offset 16: xyz, w = pad */
} DevKdInfo;        /* total: 32 bytes */

/* ---------------------------------------------------------------------------------------
 * Two levels (docs/architecture.md, "Moving content"): sub-scenes, each with its own kd-tree in
 * its own space, placed by instances; a small BVH over the instances' world bounds, rebuilt
 * every frame. A ray is transformed into a sub-scene's space on entry (its direction is not
 * renormalised, so t means the same in both spaces). A hit's id is the instance's id_base + the
 * primitive's id in its sub-scene: unique per instanced primitive, and instances are in id_base
 * order.
 * ------------------------------------------------------------------------------------- */
#define ZK_TLAS_MAX_DEPTH 64
#define ZK_NO_MATERIAL 0xFFFFFFFFu

typedef struct DevInstance {
  zk_f4 object_from_world[3]; /* offset   0: rows of the affine map world → object: x_i = row_i.xyz · p + row_i.w */
  zk_f4 bounds_min;           /* offset  48: the sub-scene's bounds in its own space; w = pad */
  zk_f4 bounds_max;           /* offset  64: w = pad */
  zk_u32 node_base;           /* offset  80: the sub-scene tree's root in the node buffer */
  zk_u32 leaf_base;           /* offset  84: its first leaf record in the leaf buffer */
  zk_u32 id_base;             /* offset  88: hit ids of this instance are id_base + local id */
  zk_u32 prim_base;           /* offset  92: the sub-scene's first primitive in the per-primitive arrays */
  zk_u32 tri_base;            /* offset  96: its first triangle in the triangle array */
  zk_u32 tri_count;           /* offset 100: local ids below this are triangles, the rest spheres */
  zk_u32 sphere_base;         /* offset 104: its first sphere in the sphere array */
  zk_u32 material;            /* offset 108: material for all its primitives, or ZK_NO_MATERIAL */
  zk_u32 pad0;                /* offset 112 */
  zk_u32 pad1;                /* offset 116 */
  zk_u32 pad2;                /* offset 120 */
  zk_u32 pad3;                /* offset 124 */
} DevInstance;                /* total: 128 bytes */

/* Top-level BVH node. Interior nodes have count 0 and their first child next to them; a
 * leaf holds one instance (first = its index, count = 1). Only an empty root (a scene with
 * nothing in it) has min > max. */
typedef struct DevTlasNode {
  zk_f4 bounds_min; /* offset  0: xyz; w = interior: index of the second child | leaf: first instance (uint bits) */
  zk_f4 bounds_max; /* offset 16: xyz; w = 0 for an interior node | leaf: instance count (uint bits) */
} DevTlasNode;      /* total: 32 bytes */

/* ---------------------------------------------------------------------------------------
 * The renderer's records (kernels/stages/, host/render/renderer.h).
 * ------------------------------------------------------------------------------------- */
#define ZK_LIGHT_POINT 0u
#define ZK_LIGHT_RECTANGLE 1u
#define ZK_LIGHT_SPHERE 2u
#define ZK_LIGHT_DISK 3u

typedef struct DevLight {
  zk_f4 position; /* offset  0: point, or the centre of the rectangle, sphere or disk; w = kind (ZK_LIGHT_*, uint bits) */
  zk_f4 color;    /* offset 16: emitted RGB (E in docs/architecture.md, "Shading model"); w = samples (uint bits; 0: the frame's) */
  zk_f4 edge_u;   /* offset 32: rectangle: an edge (full length) | disk: the unit normal of its lit side; w = radius */
  zk_f4 edge_v;   /* offset 48: rectangle: the other edge; w = pad */
} DevLight;       /* total: 64 bytes */

/* Shadow rays one shaded hit sends towards a light: one to a point light, the light's own
 * sample count (or the frame's, `area_samples`, when it has none) to an area light. The
 * renderer sizes the shadow queue by the same count shade_surface sends. */
static ZK_INLINE zk_u32 zk_light_shadow_rays(DevLight light, zk_u32 area_samples) {
  const zk_u32 own = ZK_AS_U32(light.color.w);
  return ZK_AS_U32(light.position.w) == ZK_LIGHT_POINT ? 1u : (own > 0u ? own : area_samples);
}

/* Everything a frame's stages share, passed by value. */
typedef struct DevFrame {
  zk_f4 eye;          /* offset   0: camera position; w = pad */
  zk_f4 forward;      /* offset  16: unit view direction */
  zk_f4 right;        /* offset  32: scaled to the image plane's half width at distance 1 */
  zk_f4 up;           /* offset  48: scaled to its half height */
  zk_f4 ambient;      /* offset  64: RGB */
  zk_f4 background;   /* offset  80: RGB */
  zk_u32 width;       /* offset  96: image size in pixels */
  zk_u32 height;      /* offset 100 */
  zk_u32 spp;         /* offset 104: samples per pixel */
  zk_u32 seed;        /* offset 108 */
  zk_u32 light_count; /* offset 112 */
  zk_u32 area_samples;     /* offset 116: for lights whose own count is 0 */
  zk_u32 instance_count;   /* offset 120: instances in the scene (hit ids decode through them) */
  zk_f32 ray_epsilon;      /* offset 124: offset of secondary rays off a surface, world units */
  zk_u32 max_depth;        /* offset 128: reflections/refractions after the camera ray */
  zk_u32 glossy_samples;   /* offset 132: rays in a glossy cone (at the camera ray's hit; deeper: 1) */
  zk_f32 min_weight;       /* offset 136: a ray whose weight falls below this is not traced */
  zk_u32 first_sample;     /* offset 140: index of this frame's first sample (progressive rendering) */
  zk_u32 jitter;           /* offset 144: 1: samples jittered inside the pixel; 0: through its centre */
  zk_u32 shadow_mode;      /* offset 148: ZK_SHADOWS_* */
  zk_f32 pixel_spread;     /* offset 152: a camera ray's cone spread angle per pixel, radians (texture level of detail) */
  zk_u32 pad0;             /* offset 156 */
  zk_f4 sky_zenith;        /* offset 160: RGB a miss straight along sky_up sees; w = 1: a sky gradient from background (horizon) to it, 0: the plain background */
  zk_f4 sky_up;            /* offset 176: unit up direction of the sky; w = pad */
} DevFrame;                /* total: 192 bytes */

#define ZK_SHADOWS_OPAQUE 0u
#define ZK_SHADOWS_FILTERED 1u

/* A camera, reflected or refracted ray's state beside its DevRay in the path queue. */
typedef struct DevPathState {
  zk_f4 weight;      /* offset  0: RGB throughput; w = the ray cone's width at the origin, world units (texture level of detail) */
  zk_f4 absorption;  /* offset 16: σ of the medium the ray travels in (0 in air); w = the ray cone's spread angle, radians */
  zk_u32 pixel;      /* offset 32: y * width + x */
  zk_u32 sample;     /* offset 36 */
  zk_u32 depth;      /* offset 40: 0 for camera rays, +1 per reflection or refraction */
  zk_u32 address;    /* offset 44: ray-tree address (hash of the branches taken), for random numbers */
} DevPathState;      /* total: 48 bytes */

/* What an unoccluded shadow ray adds to its pixel; beside its DevRay in the shadow queue. */
typedef struct DevShadowInfo {
  zk_f4 contribution; /* offset 0: RGB; w = pixel (uint bits) */
} DevShadowInfo;      /* total: 16 bytes */

/* The counts shade_surface hands queue slots out by (an atomic increment each); the host
 * zeroes them before a chunk and reads them after it. */
typedef struct DevQueueCounters {
  zk_u32 shadow_rays; /* offset 0: rays written to the shadow queue */
  zk_u32 next_rays;   /* offset 4: rays written to the next depth's path queue */
} DevQueueCounters;   /* total: 8 bytes */

/* Pixel sums: fixed point, ZK_FIXED_ONE per unit, added with 64-bit integer atomics so that
 * the sum is the same whatever order rays ran in
 * (docs/architecture.md, "Determinism"). */
#define ZK_FIXED_ONE 16777216.0f

/* ---------------------------------------------------------------------------------------
 * The layout contract as data: ZK_LAYOUT(S, F) lists every struct above with its size and
 * alignment, and every field with its offset. The host turns it into static_asserts
 * (host/device/layout_check.cpp); the probe_layout kernel writes what the device compiler
 * really made of each entry, and a [cl] test compares the two.
 * ------------------------------------------------------------------------------------- */
#define ZK_LAYOUT(S, F)             \
  S(DevKdNode, 8, 4)                \
  F(DevKdNode, word0, 0)            \
  F(DevKdNode, word1, 4)            \
  S(DevPrimitive, 48, 16)            \
  F(DevPrimitive, n, 0)              \
  F(DevPrimitive, b, 16)             \
  F(DevPrimitive, c, 32)             \
  S(DevRay, 32, 16)                 \
  F(DevRay, org_tmin, 0)            \
  F(DevRay, dir_tmax, 16)           \
  S(DevHit, 16, 4)                  \
  F(DevHit, t, 0)                   \
  F(DevHit, id, 4)                  \
  F(DevHit, u, 8)                   \
  F(DevHit, v, 12)                  \
  S(DevTexture, 32, 4)               \
  F(DevTexture, offset, 0)           \
  F(DevTexture, width, 4)            \
  F(DevTexture, height, 8)           \
  F(DevTexture, channels, 12)        \
  F(DevTexture, wrap, 16)            \
  F(DevTexture, levels, 20)          \
  F(DevTexture, pad1, 24)            \
  F(DevTexture, pad2, 28)            \
  S(DevMaterialParam, 48, 16)        \
  F(DevMaterialParam, value, 0)      \
  F(DevMaterialParam, uv, 16)        \
  F(DevMaterialParam, texture, 32)   \
  F(DevMaterialParam, rotation, 36)  \
  F(DevMaterialParam, rotation_cos, 40) \
  F(DevMaterialParam, rotation_sin, 44) \
  S(DevMaterial, 640, 16)            \
  F(DevMaterial, color, 0)           \
  F(DevMaterial, kd, 48)             \
  F(DevMaterial, ks, 96)             \
  F(DevMaterial, shininess, 144)     \
  F(DevMaterial, kr, 192)            \
  F(DevMaterial, gloss, 240)         \
  F(DevMaterial, kt, 288)            \
  F(DevMaterial, ior, 336)           \
  F(DevMaterial, absorption, 384)    \
  F(DevMaterial, emission, 432)      \
  F(DevMaterial, occlusion, 480)     \
  F(DevMaterial, normal_map, 528)    \
  F(DevMaterial, alpha, 576)         \
  F(DevMaterial, alpha_mode, 624)    \
  F(DevMaterial, alpha_cutoff, 628)  \
  F(DevMaterial, flags, 632)         \
  F(DevMaterial, pad0, 636)          \
  S(DevKdInfo, 32, 16)              \
  F(DevKdInfo, bounds_min, 0)       \
  F(DevKdInfo, bounds_max, 16)      \
  S(DevInstance, 128, 16)           \
  F(DevInstance, object_from_world, 0) \
  F(DevInstance, bounds_min, 48)    \
  F(DevInstance, bounds_max, 64)    \
  F(DevInstance, node_base, 80)     \
  F(DevInstance, leaf_base, 84)     \
  F(DevInstance, id_base, 88)       \
  F(DevInstance, prim_base, 92)     \
  F(DevInstance, tri_base, 96)      \
  F(DevInstance, tri_count, 100)    \
  F(DevInstance, sphere_base, 104)  \
  F(DevInstance, material, 108)     \
  F(DevInstance, pad0, 112)         \
  F(DevInstance, pad1, 116)         \
  F(DevInstance, pad2, 120)         \
  F(DevInstance, pad3, 124)         \
  S(DevTlasNode, 32, 16)            \
  F(DevTlasNode, bounds_min, 0)     \
  F(DevTlasNode, bounds_max, 16)    \
  S(DevLight, 64, 16)               \
  F(DevLight, position, 0)          \
  F(DevLight, color, 16)            \
  F(DevLight, edge_u, 32)           \
  F(DevLight, edge_v, 48)           \
  S(DevFrame, 192, 16)              \
  F(DevFrame, eye, 0)               \
  F(DevFrame, forward, 16)          \
  F(DevFrame, right, 32)            \
  F(DevFrame, up, 48)               \
  F(DevFrame, ambient, 64)          \
  F(DevFrame, background, 80)       \
  F(DevFrame, width, 96)            \
  F(DevFrame, height, 100)          \
  F(DevFrame, spp, 104)             \
  F(DevFrame, seed, 108)            \
  F(DevFrame, light_count, 112)     \
  F(DevFrame, area_samples, 116)    \
  F(DevFrame, instance_count, 120)  \
  F(DevFrame, ray_epsilon, 124)     \
  F(DevFrame, max_depth, 128)       \
  F(DevFrame, glossy_samples, 132)  \
  F(DevFrame, min_weight, 136)      \
  F(DevFrame, first_sample, 140)    \
  F(DevFrame, jitter, 144)          \
  F(DevFrame, shadow_mode, 148)     \
  F(DevFrame, pixel_spread, 152)    \
  F(DevFrame, pad0, 156)            \
  F(DevFrame, sky_zenith, 160)      \
  F(DevFrame, sky_up, 176)          \
  S(DevPathState, 48, 16)           \
  F(DevPathState, weight, 0)        \
  F(DevPathState, absorption, 16)   \
  F(DevPathState, pixel, 32)        \
  F(DevPathState, sample, 36)       \
  F(DevPathState, depth, 40)        \
  F(DevPathState, address, 44)      \
  S(DevShadowInfo, 16, 16)          \
  F(DevShadowInfo, contribution, 0) \
  S(DevQueueCounters, 8, 4)         \
  F(DevQueueCounters, shadow_rays, 0) \
  F(DevQueueCounters, next_rays, 4)

#endif /* ZRAK_SHARED_H */

// `zrak render --samples A:B --sums FILE`: one slice of a render's samples, written as its
// pixel sums (tools/zrak/zsum.h, docs/zsum-format.md), for `zrak merge` to add up.
#pragma once

#include <cstdint>
#include <string>

#include "host/render/renderer.h"
#include "host/scene/scene.h"

namespace zrak::cli {

struct SampleSlice {
  uint32_t first = 0, end = 0, total = 0;  // samples [first, end) of a render of `total`
};

// "A:B" (B excluded) within the `total` samples per pixel of the whole render; "" is all of
// them. Throws Error naming the option.
SampleSlice parse_sample_slice(const std::string& spec, int total);

// The settings that draw exactly the slice's samples of the render `full` describes: as many
// samples, numbered from `first`, jittered as the whole render jitters them (every sample
// when it has more than one).
RenderSettings slice_settings(const RenderSettings& full, const SampleSlice& slice);

// A 64-bit hash (FNV-1a) of what the image depends on but the sample count and the seed
// (those are in the .zsum header of their own): the frame record the stages read (size,
// camera, depth, light and glossy samples, ambient, background, …), the materials, lights,
// textures' texels, every mesh's vertices, triangles and placement, the spheres, the
// sub-scenes and the instances where they are now. File names are not in it (another mount
// point is the same scene). Call it after the animation was applied for the frame's time.
uint64_t scene_hash(const Scene& scene, const RenderSettings& full);

// Writes the renderer's pixel sums of the slice it just rendered to `path`.
void write_slice_sums(const std::string& path, const Scene& scene, const RenderSettings& full,
                      const SampleSlice& slice, const Renderer& renderer, const std::string& device);

}  // namespace zrak::cli

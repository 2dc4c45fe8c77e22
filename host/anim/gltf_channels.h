// Internal to host/anim: glTF 2.0 animations read from the file itself (nlohmann-json), not
// through Assimp. Assimp 5.2.5 keeps a glTF sampler's keys but not its interpolation: STEP
// comes out as linear and CUBICSPLINE as linear over the key values with the tangents dropped
// (InterpolationTest.glb shows both). Reading the samplers here keeps every mode exact.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "host/anim/animation.h"

namespace zrak::gltf {

// A .gltf or .glb: its JSON and its buffers' bytes.
struct File {
  std::string path;
  nlohmann::json doc;
  std::vector<std::vector<uint8_t>> buffers;
};

// Reads and checks the structure before anything else parses it: a GLB's header (magic,
// version 2, length = file size) and chunks, the JSON, every buffer (GLB chunk, file beside
// it or base64 data URI) at least byteLength long. Throws InputError naming what is wrong.
File read_file(const std::string& path);

// The scene's root nodes (glTF indices): scenes[scene].nodes, else every node no node lists
// as a child.
std::vector<int> scene_roots(const File& file);

// The file's animations as clips. node_index maps a glTF node index to its Skeleton index.
// A clip is named after its animation ("animation N" when unnamed) and lasts until its last
// key; morph-target ("weights") channels are skipped. Malformed channels, samplers or
// accessors are InputErrors.
std::vector<Clip> read_clips(const File& file, const std::vector<int>& node_index);

}  // namespace zrak::gltf

// Internal to host/scene (and host/anim's glTF reader): what a glTF file refers to, checked
// before anything reads it. Assimp fetches no URL and says nothing when a buffer it cannot
// open is missing: the model then loads as an empty scene. zrak says why instead.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace zrak {

// Throws InputError(path, …) unless `uri` (buffer or image `index` of the glTF `path`) is a
// data: URI or a relative path to a file beside the glTF: a URL (any scheme, https:, file:),
// an absolute path, or a file that does not exist is named with the reason.
void check_gltf_uri(const std::string& path, const std::string& what, size_t index, const std::string& uri);

// For a .gltf or .glb file: check_gltf_uri on every buffer's and image's uri. Other files,
// and glTF that does not parse (the importer reports that), pass.
void check_gltf_references(const std::string& path);

// The JSON of a .gltf file, or of a .glb's JSON chunk; null when the file cannot be read or
// does not parse (the importer reports that). model.cpp reads what Assimp 5.2 does not expose.
nlohmann::json read_gltf_json(const std::string& path);

}  // namespace zrak

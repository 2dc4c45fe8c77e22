#include "host/scene/gltf_check.h"

#include <cctype>
#include <cstdint>
#include <cstring>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "host/core/check.h"
#include "host/core/file_io.h"

namespace zrak {
namespace {

namespace fs = std::filesystem;

// The URI scheme ("https" of "https://…"), or "" when `uri` has none (RFC 3986: a letter,
// then letters, digits, '+', '-', '.', then ':'). One letter and a colon is a Windows drive.
std::string scheme_of(const std::string& uri) {
  if (uri.empty() || !std::isalpha(static_cast<unsigned char>(uri[0]))) return "";
  for (size_t i = 1; i < uri.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(uri[i]);
    if (c == ':') return i >= 2 ? uri.substr(0, i) : "";
    if (!std::isalnum(c) && c != '+' && c != '-' && c != '.') return "";
  }
  return "";
}


}  // namespace

void check_gltf_uri(const std::string& path, const std::string& what, size_t index, const std::string& uri) {
  const std::string name = what + " " + std::to_string(index);
  const std::string scheme = scheme_of(uri);
  if (scheme == "data") return;
  if (!scheme.empty())
    throw InputError(path, name + "'s uri " + quote_excerpt(uri) + " is a URL (" + scheme +
                               ":): zrak reads no URLs, only files beside the glTF and data: URIs");
  // glTF URIs are percent-encoded relative references (spec 2.0, §3.2.5).
  std::string decoded;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(static_cast<unsigned char>(uri[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
      decoded += static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      decoded += uri[i];
    }
  }
  if (fs::path(decoded).is_absolute())
    throw InputError(path, name + "'s uri " + quote_excerpt(uri) + " is an absolute path: glTF refers to files relative to itself");
  const fs::path file = fs::path(path).parent_path() / decoded;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw InputError(path, name + "'s file " + file.string() + " " +
                               (fs::exists(file, ec) ? "is not a regular file" : "does not exist"));
}

nlohmann::json read_gltf_json(const std::string& path) {
  std::vector<char> bytes;
  try {
    bytes = read_file(path);
  } catch (const InputError&) {
    return nullptr;  // the importer says why it cannot read the file
  }
  const char* begin = bytes.data();
  const char* end = bytes.data() + bytes.size();
  if (lower_extension(path) == ".glb" || (bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0)) {
    // 12-byte header, then the JSON chunk: length, type "JSON", bytes.
    if (bytes.size() < 20) return nullptr;
    uint32_t length = 0, type = 0;
    std::memcpy(&length, bytes.data() + 12, 4);
    std::memcpy(&type, bytes.data() + 16, 4);
    if (type != 0x4E4F534Au || length > bytes.size() - 20) return nullptr;
    begin = bytes.data() + 20;
    end = begin + length;
  }
  nlohmann::json doc = nlohmann::json::parse(begin, end, nullptr, /*allow_exceptions=*/false);
  return doc.is_discarded() ? nlohmann::json(nullptr) : doc;
}

void check_gltf_references(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != ".gltf" && ext != ".glb") return;
  const nlohmann::json doc = read_gltf_json(path);
  if (!doc.is_object()) return;
  for (const char* list : {"buffers", "images"}) {
    const auto it = doc.find(list);
    if (it == doc.end() || !it->is_array()) continue;
    for (size_t i = 0; i < it->size(); ++i) {
      const nlohmann::json& entry = (*it)[i];
      if (!entry.is_object() || !entry.contains("uri") || !entry["uri"].is_string()) continue;
      check_gltf_uri(path, list[0] == 'b' ? "buffer" : "image", i, entry["uri"].get<std::string>());
    }
  }
}

}  // namespace zrak

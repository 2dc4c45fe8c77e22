// glTF 2.0 files for material tests, written by the test itself: the quad |x|, |y| <= 1 at
// z = 0 facing +z (normal (0, 0, 1); glTF uv = ((x + 1) / 2, (1 - y) / 2), so zrak's v-up uv
// is ((x + 1) / 2, (y + 1) / 2)), optionally with the tangent (1, 0, 0, +1), one material
// (w = tangent_w) given as JSON and PNG images (8-bit RGBA, the bytes given) beside it.
#pragma once

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace zrak::test {

inline std::string base64_of(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t v = uint32_t(uint8_t(bytes[i])) << 16 | uint32_t(uint8_t(bytes[i + 1])) << 8 | uint8_t(bytes[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out += k[(v >> s) & 63];
  }
  if (i + 1 == bytes.size()) {
    const uint32_t v = uint32_t(uint8_t(bytes[i])) << 16;
    out += k[(v >> 18) & 63], out += k[(v >> 12) & 63], out += "==";
  } else if (i + 2 == bytes.size()) {
    const uint32_t v = uint32_t(uint8_t(bytes[i])) << 16 | uint32_t(uint8_t(bytes[i + 1])) << 8;
    out += k[(v >> 18) & 63], out += k[(v >> 12) & 63], out += k[(v >> 6) & 63], out += '=';
  }
  return out;
}

// An 8-bit RGBA PNG of `rgba` (4 bytes a pixel, rows top to bottom), deflate's stored blocks:
// the bytes arrive exactly as given.
inline std::string png_rgba(int width, int height, const std::vector<uint8_t>& rgba) {
  static uint32_t table[256];
  static bool made = false;
  if (!made) {
    for (uint32_t n = 0; n < 256; ++n) {
      uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      table[n] = c;
    }
    made = true;
  }
  const auto be32 = [](std::string& s, uint32_t v) {
    for (int sh = 24; sh >= 0; sh -= 8) s += static_cast<char>((v >> sh) & 0xFF);
  };
  std::string out("\x89PNG\r\n\x1a\n", 8);
  const auto chunk = [&](const char* type, const std::string& data) {
    be32(out, static_cast<uint32_t>(data.size()));
    const std::string body = std::string(type, 4) + data;
    out += body;
    uint32_t c = 0xFFFFFFFFu;
    for (unsigned char b : body) c = table[(c ^ b) & 0xFF] ^ (c >> 8);
    be32(out, c ^ 0xFFFFFFFFu);
  };
  std::string ihdr;
  be32(ihdr, static_cast<uint32_t>(width));
  be32(ihdr, static_cast<uint32_t>(height));
  ihdr += std::string("\x08\x06\x00\x00\x00", 5);  // 8-bit RGBA
  chunk("IHDR", ihdr);
  std::string raw;
  for (int y = 0; y < height; ++y) {
    raw += '\0';  // filter: none
    raw.append(reinterpret_cast<const char*>(&rgba[size_t(y) * size_t(width) * 4]), size_t(width) * 4);
  }
  std::string z("\x78\x01", 2);
  for (size_t at = 0; at < raw.size() || at == 0;) {
    const size_t n = std::min<size_t>(65535, raw.size() - at);
    const bool last = at + n >= raw.size();
    z += static_cast<char>(last ? 1 : 0);
    z += static_cast<char>(n & 0xFF), z += static_cast<char>(n >> 8);
    z += static_cast<char>(~n & 0xFF), z += static_cast<char>((~n >> 8) & 0xFF);
    z.append(raw, at, n);
    at += n;
    if (last) break;
  }
  uint32_t a = 1, b = 0;
  for (unsigned char c : raw) a = (a + c) % 65521, b = (b + a) % 65521;
  be32(z, b << 16 | a);
  chunk("IDAT", z);
  chunk("IEND", "");
  return out;
}

// A 4 × 4 image of four 2 × 2 blocks: quadrant[0] top left, [1] top right, [2] bottom left,
// [3] bottom right (RGBA each). Bilinear filtering gives a quadrant's value exactly where the
// texture coordinates lie 1/8 or more inside its half of the image (and 1/8 from the edges
// for REPEAT).
inline std::vector<uint8_t> quadrants(const uint8_t quadrant[4][4]) {
  std::vector<uint8_t> px(4 * 4 * 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x)
      for (int c = 0; c < 4; ++c) px[(size_t(y) * 4 + size_t(x)) * 4 + size_t(c)] = quadrant[(y / 2) * 2 + x / 2][c];
  return px;
}

struct GltfImage {
  std::string file;  // written beside the glTF
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;
};

// Writes DIR/NAME.gltf: the quad with `material` (its textures index `images` in order, each
// its own texture with the default sampler, REPEAT) and the PNGs.
inline std::string write_gltf_quad(const std::string& dir, const std::string& name, const nlohmann::json& material,
                                   const std::vector<GltfImage>& images, bool tangents,
                                   const std::vector<std::string>& extensions = {}, float tangent_w = 1.0f) {
  const float pos[12] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
  const float nrm[12] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  const float uv[8] = {0, 1, 1, 1, 1, 0, 0, 0};
  const float w = tangent_w;
  const float tan[16] = {1, 0, 0, w, 1, 0, 0, w, 1, 0, 0, w, 1, 0, 0, w};
  const uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
  std::string buf;
  const auto add = [&](const void* p, size_t n) {
    const size_t at = buf.size();
    buf.append(static_cast<const char*>(p), n);
    return at;
  };
  const size_t p_at = add(pos, sizeof pos), n_at = add(nrm, sizeof nrm), uv_at = add(uv, sizeof uv);
  const size_t t_at = add(tan, sizeof tan), i_at = add(idx, sizeof idx);
  using nlohmann::json;
  json views = json::array({{{"buffer", 0}, {"byteOffset", p_at}, {"byteLength", sizeof pos}},
                            {{"buffer", 0}, {"byteOffset", n_at}, {"byteLength", sizeof nrm}},
                            {{"buffer", 0}, {"byteOffset", uv_at}, {"byteLength", sizeof uv}},
                            {{"buffer", 0}, {"byteOffset", t_at}, {"byteLength", sizeof tan}},
                            {{"buffer", 0}, {"byteOffset", i_at}, {"byteLength", sizeof idx}}});
  json accessors = json::array(
      {{{"bufferView", 0}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}, {"min", {-1, -1, 0}}, {"max", {1, 1, 0}}},
       {{"bufferView", 1}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}},
       {{"bufferView", 2}, {"componentType", 5126}, {"count", 4}, {"type", "VEC2"}},
       {{"bufferView", 3}, {"componentType", 5126}, {"count", 4}, {"type", "VEC4"}},
       {{"bufferView", 4}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}}});
  json attributes = {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}};
  if (tangents) attributes["TANGENT"] = 3;
  json doc = {{"asset", {{"version", "2.0"}}},
              {"buffers", json::array({{{"byteLength", buf.size()},
                                        {"uri", "data:application/octet-stream;base64," + base64_of(buf)}}})},
              {"bufferViews", views},
              {"accessors", accessors},
              {"materials", json::array({material})},
              {"meshes", json::array({{{"primitives", json::array({{{"attributes", attributes}, {"indices", 4},
                                                                     {"material", 0}}})}}})},
              {"nodes", json::array({{{"mesh", 0}}})},
              {"scenes", json::array({{{"nodes", {0}}}})},
              {"scene", 0}};
  if (!extensions.empty()) doc["extensionsUsed"] = extensions;
  if (!images.empty()) {
    doc["images"] = json::array();
    doc["textures"] = json::array();
    for (size_t i = 0; i < images.size(); ++i) {
      std::ofstream(dir + "/" + images[i].file, std::ios::binary)
          << png_rgba(images[i].width, images[i].height, images[i].rgba);
      doc["images"].push_back({{"uri", images[i].file}});
      doc["textures"].push_back({{"source", i}});
    }
  }
  const std::string path = dir + "/" + name + ".gltf";
  std::ofstream(path) << doc.dump(1);
  return path;
}

}  // namespace zrak::test

// JSON documents for zrak's scene files: nlohmann-json parsing with the line of every
// element (nlohmann keeps no positions, so the text is walked once more), and typed access
// (Node) whose every error names the file, line and key path. Used by scene_json.cpp.
#pragma once

#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include <filesystem>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include "host/core/math.h"

namespace zrak::json_doc {

using json = nlohmann::json;

struct Document {
  std::string path;  // as reached from the top file, for messages
  std::filesystem::path dir;      // relative paths inside the file start here
  json root;
  std::unordered_map<std::string, long> lines;  // element path ("objects[2].sphere") → line
};

// Reads and parses `path`: InputError with line and column for malformed JSON; rejects
// duplicate keys, nesting deeper than 256 and numbers that overflow.
std::unique_ptr<Document> parse_document(const std::string& path);

std::string child_path(const std::string& parent, const std::string& key);
std::string index_path(const std::string& parent, size_t i);

// InputError "file:line: path: what" (the line when the index knows the element).
[[noreturn]] void fail_at(const Document& doc, const std::string& path, const std::string& what);

// "unknown KIND 'word'; did you mean 'best'?" when one is close, else the list of known names.
std::string unknown_name(const std::string& kind, const std::string& word, const std::vector<std::string>& known);

// An element of a document with its path, so every error can say where it is.
struct Node {
  const Document* doc;
  const json* v;
  std::string path;

  [[noreturn]] void fail(const std::string& what) const { fail_at(*doc, path, what); }
  bool has(const char* key) const { return v->contains(key); }
  Node operator[](const std::string& key) const { return {doc, &v->at(key), child_path(path, key)}; }
  Node item(size_t i) const { return {doc, &(*v)[i], index_path(path, i)}; }
  std::string found() const {
    std::string text = v->dump();
    if (text.size() > 40) text = text.substr(0, 37) + "...";
    return std::string("found ") + v->type_name() + " " + text;
  }

  // An object whose keys are all in `known`.
  void expect_object(const std::vector<std::string>& known) const {
    if (!v->is_object()) fail("expected an object { … }, " + found());
    for (const auto& [key, value] : v->items())
      if (std::find(known.begin(), known.end(), key) == known.end())
        (*this)[key].fail(unknown_name("key", key, known));
  }
  void expect_array() const {
    if (!v->is_array()) fail("expected an array [ … ], " + found());
  }
  Node require(const char* key) const {
    if (!has(key)) fail(std::string("missing key '") + key + "'");
    return (*this)[key];
  }
  void exclusive(const char* a, const char* b) const {
    if (has(a) && has(b)) fail(std::string("give either '") + a + "' or '" + b + "', not both");
  }

  float number() const {
    if (!v->is_number()) fail("expected a number, " + found());
    const float f = static_cast<float>(v->get<double>());
    if (!std::isfinite(f)) fail("the number " + v->dump() + " is out of range for a float");
    return f;
  }
  float number_min(float lo, bool inclusive = true) const {
    const float f = number();
    if (inclusive ? !(f >= lo) : !(f > lo))
      fail("must be " + std::string(inclusive ? ">= " : "> ") + json(lo).dump() + ", found " + v->dump());
    return f;
  }
  long long integer(long long lo, long long hi) const {
    if (!v->is_number_integer()) fail("expected a whole number, " + found());
    const bool too_big = v->is_number_unsigned() && v->get<unsigned long long>() > static_cast<unsigned long long>(hi);
    const long long i = too_big ? hi : v->get<long long>();
    if (too_big || i < lo || i > hi)
      fail("must be between " + std::to_string(lo) + " and " + std::to_string(hi) + ", found " + v->dump());
    return i;
  }
  std::string string() const {
    if (!v->is_string()) fail("expected a string, " + found());
    return v->get<std::string>();
  }
  std::vector<float> numbers(size_t count) const {
    if (!v->is_array() || v->size() != count)
      fail("expected an array of " + std::to_string(count) + " numbers, " + found());
    std::vector<float> out;
    for (size_t i = 0; i < count; ++i) out.push_back(item(i).number());
    return out;
  }
  Vec2 vec2() const {
    const auto n = numbers(2);
    return {n[0], n[1]};
  }
  Vec3 vec3() const {
    const auto n = numbers(3);
    return {n[0], n[1], n[2]};
  }
  // [r, g, b] or one number for grey; every component >= 0.
  Vec3 rgb() const {
    const Vec3 c = v->is_number() ? Vec3(number()) : vec3();
    if (c.x < 0 || c.y < 0 || c.z < 0) fail("colour components must be >= 0, found " + v->dump());
    return c;
  }
  Vec3 direction() const {
    const Vec3 d = vec3();
    if (!(glm::length(d) > 0)) fail("a direction must not be the zero vector");
    return glm::normalize(d);
  }
  // [w, x, y, z] or {"w", "x", "y", "z"}; normalised, never the zero quaternion.
  glm::quat quaternion() const {
    glm::quat q;
    if (v->is_object()) {
      expect_object({"w", "x", "y", "z"});
      q = glm::quat(require("w").number(), require("x").number(), require("y").number(),
                    require("z").number());
    } else {
      const auto n = numbers(4);
      q = glm::quat(n[0], n[1], n[2], n[3]);  // glm's constructor takes w first, as the file does
    }
    if (!(glm::length(q) > 0)) fail("the zero quaternion is no rotation");
    return glm::normalize(q);
  }
};


}  // namespace zrak::json_doc

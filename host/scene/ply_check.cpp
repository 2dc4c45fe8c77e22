#include "host/scene/ply_check.h"

#include <cstdint>
#include <cstring>
#include <sstream>
#include <vector>

#include "host/core/check.h"
#include "host/core/file_io.h"

namespace zrak {
namespace {

enum class Format { kAscii, kBinaryLittle, kBinaryBig };

struct Property {
  int size = 0;        // bytes of a scalar, or of each list item
  int count_size = 0;  // bytes of a list's count; 0 for a scalar
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> properties;
};

int type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

uint64_t read_count(const unsigned char* p, int size, bool big_endian) {
  uint64_t v = 0;
  for (int i = 0; i < size; ++i) v |= uint64_t(p[big_endian ? i : size - 1 - i]) << (8 * (size - 1 - i));
  return v;
}

}  // namespace

void check_ply_structure(const std::string& path) {
  const std::vector<char> bytes = read_file(path);
  // The header: text lines up to "end_header".
  size_t pos = 0;
  long line = 0;
  auto next_line = [&](std::string& out) {
    if (pos >= bytes.size()) return false;
    const void* nl = std::memchr(bytes.data() + pos, '\n', bytes.size() - pos);
    const size_t end = nl ? static_cast<const char*>(nl) - bytes.data() : bytes.size();
    out.assign(bytes.data() + pos, end - pos);
    if (!out.empty() && out.back() == '\r') out.pop_back();
    pos = nl ? end + 1 : bytes.size();
    ++line;
    return true;
  };

  std::string text;
  if (!next_line(text) || text != "ply") throw InputError(path, 1, "not a PLY file (expected 'ply' on the first line)");
  Format format = Format::kAscii;
  bool have_format = false, ended = false;
  std::vector<Element> elements;
  while (next_line(text)) {
    std::istringstream in(text);
    std::string word;
    in >> word;
    if (word.empty() || word == "comment" || word == "obj_info") continue;
    if (word == "end_header") {
      ended = true;
      break;
    }
    if (word == "format") {
      std::string f;
      in >> f;
      if (f == "ascii") format = Format::kAscii;
      else if (f == "binary_little_endian") format = Format::kBinaryLittle;
      else if (f == "binary_big_endian") format = Format::kBinaryBig;
      else throw InputError(path, line, "unknown PLY format '" + f + "'");
      have_format = true;
    } else if (word == "element") {
      Element e;
      if (!(in >> e.name >> e.count)) throw InputError(path, line, "expected 'element NAME COUNT'");
      elements.push_back(e);
    } else if (word == "property") {
      if (elements.empty()) throw InputError(path, line, "a property before any element");
      std::string type;
      in >> type;
      Property p;
      if (type == "list") {
        std::string count_type, item_type;
        in >> count_type >> item_type;
        p.count_size = type_size(count_type);
        p.size = type_size(item_type);
        if (p.count_size == 0 || p.size == 0) throw InputError(path, line, "unknown list property types");
      } else {
        p.size = type_size(type);
        if (p.size == 0) throw InputError(path, line, "unknown property type '" + type + "'");
      }
      elements.back().properties.push_back(p);
    } else {
      if (pos >= bytes.size()) break;  // a header cut off in the middle of a line
      throw InputError(path, line, "unexpected header line '" + text + "'");
    }
  }
  if (!ended) throw InputError(path, line, "the header has no 'end_header' (truncated file?)");
  if (!have_format) throw InputError(path, line, "the header has no 'format' line");

  // The body: every element the header declares must be there, whole.
  auto truncated = [&](const Element& e, uint64_t i) {
    return InputError(path, "truncated: element '" + e.name + "' " + std::to_string(i) + " of " +
                                std::to_string(e.count) + " is missing or incomplete");
  };
  if (format == Format::kAscii) {
    std::istringstream body(std::string(bytes.data() + pos, bytes.size() - pos));
    std::string token;
    for (const Element& e : elements)
      for (uint64_t i = 0; i < e.count; ++i)
        for (const Property& p : e.properties) {
          if (!(body >> token)) throw truncated(e, i);
          if (p.count_size == 0) continue;
          const unsigned long n = std::strtoul(token.c_str(), nullptr, 10);
          for (unsigned long k = 0; k < n; ++k)
            if (!(body >> token)) throw truncated(e, i);
        }
    return;
  }
  const bool big = format == Format::kBinaryBig;
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  for (const Element& e : elements) {
    // Fixed-size elements are checked at once; those with lists are walked.
    bool fixed = true;
    uint64_t stride = 0;
    for (const Property& p : e.properties) {
      fixed = fixed && p.count_size == 0;
      stride += p.size;
    }
    if (fixed) {
      if (stride != 0 && (bytes.size() - pos) / stride < e.count) throw truncated(e, (bytes.size() - pos) / stride);
      pos += stride * e.count;
      continue;
    }
    for (uint64_t i = 0; i < e.count; ++i)
      for (const Property& p : e.properties) {
        if (bytes.size() - pos < static_cast<size_t>(p.count_size ? p.count_size : p.size)) throw truncated(e, i);
        if (p.count_size == 0) {
          pos += p.size;
          continue;
        }
        const uint64_t n = read_count(data + pos, p.count_size, big);
        pos += p.count_size;
        if ((bytes.size() - pos) / p.size < n) throw truncated(e, i);
        pos += n * p.size;
      }
  }
}

}  // namespace zrak

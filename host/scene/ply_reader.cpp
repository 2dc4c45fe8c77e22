#include "host/scene/ply_reader.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string_view>
#include <unordered_set>
#include <vector>

#include "host/core/check.h"
#include "host/core/file_io.h"

namespace zrak {
namespace {

// --- Types ---------------------------------------------------------------------------------

enum class Type : uint8_t { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

struct TypeName {
  const char* name;
  Type type;
};
constexpr TypeName kTypeNames[] = {
    {"char", Type::kInt8},      {"uchar", Type::kUint8},    {"short", Type::kInt16},
    {"ushort", Type::kUint16},  {"int", Type::kInt32},      {"uint", Type::kUint32},
    {"float", Type::kFloat32},  {"double", Type::kFloat64}, {"int8", Type::kInt8},
    {"uint8", Type::kUint8},    {"int16", Type::kInt16},    {"uint16", Type::kUint16},
    {"int32", Type::kInt32},    {"uint32", Type::kUint32},  {"float32", Type::kFloat32},
    {"float64", Type::kFloat64}};
constexpr const char* kTypeList =
    "char, uchar, short, ushort, int, uint, float, double, int8, uint8, int16, uint16, int32, "
    "uint32, float32 or float64";

bool parse_type(std::string_view word, Type& out) {
  for (const TypeName& t : kTypeNames)
    if (word == t.name) {
      out = t.type;
      return true;
    }
  return false;
}

size_t size_of(Type t) {
  switch (t) {
    case Type::kInt8:
    case Type::kUint8:
      return 1;
    case Type::kInt16:
    case Type::kUint16:
      return 2;
    case Type::kInt32:
    case Type::kUint32:
    case Type::kFloat32:
      return 4;
    case Type::kFloat64:
      return 8;
  }
  return 0;
}

bool is_integer(Type t) { return t != Type::kFloat32 && t != Type::kFloat64; }

const char* name_of(Type t) {
  for (const TypeName& n : kTypeNames)
    if (n.type == t) return n.name;
  return "?";
}

// The range of an integer type, for ascii values.
void range_of(Type t, int64_t& lo, int64_t& hi) {
  switch (t) {
    case Type::kInt8:
      lo = INT8_MIN;
      hi = INT8_MAX;
      return;
    case Type::kUint8:
      lo = 0;
      hi = UINT8_MAX;
      return;
    case Type::kInt16:
      lo = INT16_MIN;
      hi = INT16_MAX;
      return;
    case Type::kUint16:
      lo = 0;
      hi = UINT16_MAX;
      return;
    case Type::kInt32:
      lo = INT32_MIN;
      hi = INT32_MAX;
      return;
    default:
      lo = 0;
      hi = UINT32_MAX;
      return;
  }
}

// --- The header ----------------------------------------------------------------------------

enum class Format { kAscii, kBinaryLittle, kBinaryBig };

// What a property means to zrak; everything else is read past.
enum class Role : uint8_t { kSkip, kX, kY, kZ, kNx, kNy, kNz, kU, kV, kIndices };

struct Property {
  std::string name;
  bool list = false;
  Type count_type = Type::kUint8;  // lists only
  Type type = Type::kFloat32;      // the scalar, or each list item
  Role role = Role::kSkip;
  long line = 0;
};

struct Element {
  std::string name;
  uint64_t count = 0;
  long line = 0;
  std::vector<Property> properties;
  bool has_list = false;
  // The fewest bytes a record can take: binary, the scalars and the list counts (a face's index
  // list at least 3 items); ascii, a character and a separator per value.
  uint64_t min_bytes = 0;
};

struct Header {
  Format format = Format::kAscii;
  std::vector<Element> elements;
  size_t data_offset = 0;  // the first byte after "end_header\n"
  long lines = 0;          // end_header's line
  int vertex = -1, face = -1;
  bool normals = false, uvs = false;
};

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
bool is_space(char c) { return is_blank(c) || c == '\n'; }

// A header line or token as it may appear in a message: printable, and not too long.
std::string quote(std::string_view s) {
  std::string out;
  for (char c : s.substr(0, 60)) out += (c >= 32 && c < 127) ? c : '?';
  if (s.size() > 60) out += "...";
  return "'" + out + "'";
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_blank(line[i])) ++i;
    const size_t start = i;
    while (i < line.size() && !is_blank(line[i])) ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

bool parse_u64(std::string_view s, uint64_t& out) {
  if (s.empty() || s[0] < '0' || s[0] > '9') return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

uint64_t saturating_mul(uint64_t a, uint64_t b) {
  if (a != 0 && b > std::numeric_limits<uint64_t>::max() / a)
    return std::numeric_limits<uint64_t>::max();
  return a * b;
}

uint64_t saturating_add(uint64_t a, uint64_t b) {
  return b > std::numeric_limits<uint64_t>::max() - a ? std::numeric_limits<uint64_t>::max()
                                                      : a + b;
}

const char* format_name(Format f) {
  switch (f) {
    case Format::kAscii:
      return "ascii";
    case Format::kBinaryLittle:
      return "binary little-endian";
    case Format::kBinaryBig:
      return "binary big-endian";
  }
  return "?";
}

Property* find(Element& e, const char* name) {
  for (Property& p : e.properties)
    if (p.name == name) return &p;
  return nullptr;
}

// Gives the vertex and face properties their roles; checks what zrak needs is there.
void assign_roles(const std::string& name, Header& h) {
  if (h.vertex >= 0) {
    Element& v = h.elements[h.vertex];
    auto scalar = [&](const char* prop, Role role, bool required) {
      Property* p = find(v, prop);
      if (p == nullptr) {
        if (required)
          throw InputError(name, v.line,
                           "element 'vertex' has no property '" + std::string(prop) +
                               "' (a vertex needs x, y and z)");
        return false;
      }
      if (p->list)
        throw InputError(name, p->line,
                         "vertex property '" + p->name + "' must be a scalar, not a list");
      p->role = role;
      return true;
    };
    scalar("x", Role::kX, true);
    scalar("y", Role::kY, true);
    scalar("z", Role::kZ, true);
    const int normals = int(find(v, "nx") != nullptr) + int(find(v, "ny") != nullptr) +
                        int(find(v, "nz") != nullptr);
    if (normals != 0 && normals != 3)
      throw InputError(
          name, v.line,
          "element 'vertex' has only some of the normal properties nx, ny, nz (all three or none)");
    if (normals == 3) {
      scalar("nx", Role::kNx, true);
      scalar("ny", Role::kNy, true);
      scalar("nz", Role::kNz, true);
      h.normals = true;
    }
    static const char* const kUv[][2] = {
        {"u", "v"}, {"s", "t"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}};
    for (const auto& pair : kUv) {
      const bool has_u = find(v, pair[0]) != nullptr, has_v = find(v, pair[1]) != nullptr;
      if (h.uvs || (!has_u && !has_v)) continue;
      if (has_u != has_v)
        throw InputError(name, v.line,
                         std::string("element 'vertex' has the texture coordinate '") +
                             pair[has_u ? 0 : 1] + "' without '" + pair[has_u ? 1 : 0] + "'");
      scalar(pair[0], Role::kU, true);
      scalar(pair[1], Role::kV, true);
      h.uvs = true;
    }
  }
  if (h.face >= 0) {
    Element& f = h.elements[h.face];
    Property* indices = find(f, "vertex_indices");
    Property* other = find(f, "vertex_index");
    if (indices != nullptr && other != nullptr)
      throw InputError(name, other->line,
                       "element 'face' has both 'vertex_indices' and 'vertex_index'");
    if (indices == nullptr) indices = other;
    if (indices == nullptr)
      throw InputError(name, f.line,
                       "element 'face' has no list property 'vertex_indices' (or 'vertex_index')");
    if (!indices->list)
      throw InputError(name, indices->line, "face property '" + indices->name + "' must be a list");
    if (!is_integer(indices->type))
      throw InputError(name, indices->line,
                       "face property '" + indices->name + "' must list an integer type, not " +
                           name_of(indices->type));
    indices->role = Role::kIndices;
    if (h.vertex < 0 && f.count > 0)
      throw InputError(name, f.line, "the file has faces but no 'vertex' element");
  }
}

Header parse_header(const std::string& name, const char* data, size_t size) {
  Header h;
  size_t pos = 0;
  long line = 0;
  std::string_view text;
  auto next_line = [&]() {
    if (pos >= size) return false;
    const void* nl = std::memchr(data + pos, '\n', size - pos);
    const size_t end = nl ? static_cast<size_t>(static_cast<const char*>(nl) - data) : size;
    text = std::string_view(data + pos, end - pos);
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    pos = nl ? end + 1 : size;
    ++line;
    return nl != nullptr;  // a last line without '\n' is a header cut short
  };

  const bool whole = next_line();
  if (split(text).size() != 1 || split(text)[0] != "ply")
    throw InputError(
        name, 1, "not a PLY file (expected 'ply' on the first line, found " + quote(text) + ")");
  if (!whole) throw InputError(name, 1, "the header ends after 'ply' (truncated file?)");
  bool have_format = false;
  // Names seen so far (sets: a header may declare very many).
  std::unordered_set<std::string> element_names, property_names;
  for (;;) {
    if (pos >= size)
      throw InputError(name, line, "the header has no 'end_header' line (truncated file?)");
    const bool terminated = next_line();
    const std::vector<std::string_view> w = split(text);
    if (!terminated && !(w.size() == 1 && w[0] == "end_header"))
      throw InputError(name, line,
                       "the header is cut off in this line, before 'end_header' (truncated file?)");
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    const std::string_view key = w[0];
    if (key == "end_header") {
      if (w.size() != 1)
        throw InputError(name, line, "expected 'end_header' alone, found " + quote(text));
      break;
    }
    if (key == "format") {
      if (have_format) throw InputError(name, line, "a second 'format' line");
      if (w.size() != 3)
        throw InputError(
            name, line,
            "expected 'format ascii|binary_little_endian|binary_big_endian 1.0', found " +
                quote(text));
      if (w[1] == "ascii")
        h.format = Format::kAscii;
      else if (w[1] == "binary_little_endian")
        h.format = Format::kBinaryLittle;
      else if (w[1] == "binary_big_endian")
        h.format = Format::kBinaryBig;
      else
        throw InputError(name, line,
                         "unknown PLY format " + quote(w[1]) +
                             " (expected ascii, binary_little_endian or binary_big_endian)");
      if (w[2] != "1.0" && w[2] != "1")
        throw InputError(name, line, "unsupported PLY version " + quote(w[2]) + " (expected 1.0)");
      have_format = true;
    } else if (key == "element") {
      if (!have_format) throw InputError(name, line, "an 'element' line before the 'format' line");
      Element e;
      if (w.size() != 3 || !parse_u64(w[2], e.count))
        throw InputError(
            name, line,
            "expected 'element NAME COUNT' (COUNT a whole number >= 0), found " + quote(text));
      e.name = std::string(w[1]);
      e.line = line;
      if (!element_names.insert(e.name).second)
        throw InputError(name, line, "a second element '" + e.name + "'");
      property_names.clear();
      if (e.name == "vertex") h.vertex = static_cast<int>(h.elements.size());
      if (e.name == "face") h.face = static_cast<int>(h.elements.size());
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty())
        throw InputError(name, line, "a 'property' line before any 'element' line");
      Property p;
      p.line = line;
      if (w.size() >= 2 && w[1] == "list") {
        if (w.size() != 5)
          throw InputError(
              name, line,
              "expected 'property list COUNT_TYPE ITEM_TYPE NAME', found " + quote(text));
        if (!parse_type(w[2], p.count_type))
          throw InputError(
              name, line,
              "unknown list count type " + quote(w[2]) + " (expected " + kTypeList + ")");
        if (!is_integer(p.count_type))
          throw InputError(name, line,
                           "a list's count type must be an integer type, not " + quote(w[2]));
        if (!parse_type(w[3], p.type))
          throw InputError(
              name, line,
              "unknown list item type " + quote(w[3]) + " (expected " + kTypeList + ")");
        p.list = true;
        p.name = std::string(w[4]);
      } else {
        if (w.size() != 3)
          throw InputError(
              name, line,
              "expected 'property TYPE NAME' or 'property list COUNT_TYPE ITEM_TYPE NAME', found " +
                  quote(text));
        if (!parse_type(w[1], p.type))
          throw InputError(
              name, line, "unknown property type " + quote(w[1]) + " (expected " + kTypeList + ")");
        p.name = std::string(w[2]);
      }
      Element& e = h.elements.back();
      if (!property_names.insert(p.name).second)
        throw InputError(name, line,
                         "element '" + e.name + "' has a second property '" + p.name + "'");
      e.has_list = e.has_list || p.list;
      e.properties.push_back(std::move(p));
    } else {
      throw InputError(
          name, line,
          "unexpected header line " + quote(text) +
              " (expected comment, obj_info, format, element, property or end_header)");
    }
  }
  if (!have_format) throw InputError(name, line, "the header has no 'format' line");
  h.data_offset = pos;
  h.lines = line;
  assign_roles(name, h);

  // The fewest bytes each record takes, and the declared counts against what the file has.
  const bool ascii = h.format == Format::kAscii;
  for (Element& e : h.elements) {
    e.min_bytes = 0;
    for (const Property& p : e.properties) {
      const uint64_t items = p.role == Role::kIndices ? 3 : 0;
      e.min_bytes +=
          ascii ? 2 * (1 + (p.list ? items : 0))
                : (p.list ? size_of(p.count_type) + items * size_of(p.type) : size_of(p.type));
    }
  }
  const uint64_t available = size - h.data_offset;
  uint64_t needed = 0;
  for (const Element& e : h.elements) {
    if (e.min_bytes == 0) continue;  // no properties: records take no bytes
    // The last value of an ascii file needs no separator after it.
    const uint64_t before = needed;
    needed = saturating_add(needed, saturating_mul(e.count, e.min_bytes));
    const uint64_t slack = ascii ? 1 : 0;
    if (needed > saturating_add(available, slack)) {
      const uint64_t left = available + slack > before ? available + slack - before : 0;
      const uint64_t first_missing = std::min<uint64_t>(e.count - 1, left / e.min_bytes);
      throw InputError(
          name, "truncated: element '" + e.name + "' " + std::to_string(first_missing) + " of " +
                    std::to_string(e.count) +
                    " (0-based) cannot be in the file: the header (line " + std::to_string(e.line) +
                    ") declares " + std::to_string(e.count) + " records of at least " +
                    std::to_string(e.min_bytes) + " bytes each (" + format_name(h.format) +
                    (ascii ? ": a value and a separator per property" : "") + "), but only " +
                    std::to_string(available) + " bytes follow the header");
    }
  }
  if (h.vertex >= 0 && h.elements[h.vertex].count > std::numeric_limits<uint32_t>::max())
    throw InputError(name, h.elements[h.vertex].line,
                     "element 'vertex' has " + std::to_string(h.elements[h.vertex].count) +
                         " records; zrak indexes at most 4294967295 vertices");
  if (h.face >= 0 && h.elements[h.face].count > std::numeric_limits<uint32_t>::max())
    throw InputError(name, h.elements[h.face].line,
                     "element 'face' has " + std::to_string(h.elements[h.face].count) +
                         " records; zrak indexes at most 4294967295 triangles");
  return h;
}

// --- The data ------------------------------------------------------------------------------

bool host_is_big_endian() {
  const uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 0;
}

template <typename T>
T load(const unsigned char* p, bool swap) {
  T v;
  if (!swap) {
    std::memcpy(&v, p, sizeof v);
  } else {
    unsigned char b[sizeof(T)];
    for (size_t i = 0; i < sizeof(T); ++i) b[i] = p[sizeof(T) - 1 - i];
    std::memcpy(&v, b, sizeof v);
  }
  return v;
}

double load_real(const unsigned char* p, Type t, bool swap) {
  switch (t) {
    case Type::kInt8:
      return load<int8_t>(p, swap);
    case Type::kUint8:
      return load<uint8_t>(p, swap);
    case Type::kInt16:
      return load<int16_t>(p, swap);
    case Type::kUint16:
      return load<uint16_t>(p, swap);
    case Type::kInt32:
      return load<int32_t>(p, swap);
    case Type::kUint32:
      return load<uint32_t>(p, swap);
    case Type::kFloat32:
      return load<float>(p, swap);
    case Type::kFloat64:
      return load<double>(p, swap);
  }
  return 0.0;
}

int64_t load_int(const unsigned char* p, Type t, bool swap) {
  switch (t) {
    case Type::kInt8:
      return load<int8_t>(p, swap);
    case Type::kUint8:
      return load<uint8_t>(p, swap);
    case Type::kInt16:
      return load<int16_t>(p, swap);
    case Type::kUint16:
      return load<uint16_t>(p, swap);
    case Type::kInt32:
      return load<int32_t>(p, swap);
    case Type::kUint32:
      return load<uint32_t>(p, swap);
    default:
      return 0;  // lists' counts and face indices are integers (checked in the header)
  }
}

// Builds the mesh record by record, whatever the format.
class Reader {
 public:
  Reader(const std::string& name, const char* data, size_t size, const Header& h)
      : name_(name), data_(data), size_(size), h_(h) {
    if (h.vertex >= 0) vertex_count_ = h.elements[h.vertex].count;
    mesh_.source = name;
  }

  Mesh run() {
    mesh_.positions.resize(vertex_count_, Vec3(0.0f));
    if (h_.normals) mesh_.normals.resize(vertex_count_, Vec3(0.0f));
    if (h_.uvs) mesh_.uvs.resize(vertex_count_, Vec2(0.0f));
    // Counts were checked against the file's size: each face record is at least one triangle.
    if (h_.face >= 0) mesh_.triangles.reserve(h_.elements[h_.face].count);
    if (h_.format == Format::kAscii)
      read_ascii();
    else
      read_binary();
    return std::move(mesh_);
  }

 private:
  // --- Storing ---
  void store(Role role, uint64_t record, float value) {
    switch (role) {
      case Role::kX:
        mesh_.positions[record].x = value;
        break;
      case Role::kY:
        mesh_.positions[record].y = value;
        break;
      case Role::kZ:
        mesh_.positions[record].z = value;
        break;
      case Role::kNx:
        mesh_.normals[record].x = value;
        break;
      case Role::kNy:
        mesh_.normals[record].y = value;
        break;
      case Role::kNz:
        mesh_.normals[record].z = value;
        break;
      case Role::kU:
        mesh_.uvs[record].x = value;
        break;
      case Role::kV:
        mesh_.uvs[record].y = value;
        break;
      default:
        break;
    }
  }

  // Checks a vertex index; returns the problem, or "" when it is good.
  std::string index_problem(int64_t index) const {
    if (index < 0) return "vertex index " + std::to_string(index) + " is negative";
    if (static_cast<uint64_t>(index) >= vertex_count_)
      return "vertex index " + std::to_string(index) + " is out of range (the file has " +
             std::to_string(vertex_count_) + " vertices" +
             (vertex_count_ ? ": 0 to " + std::to_string(vertex_count_ - 1) : std::string()) + ")";
    return std::string();
  }

  // The fan (0, k, k+1) of polygon_, face order kept.
  void emit_polygon() {
    const size_t n = polygon_.size();
    if (mesh_.triangles.size() + (n - 2) > std::numeric_limits<uint32_t>::max())
      throw InputError(name_, "more than 4294967295 triangles: more than zrak indexes");
    for (size_t k = 1; k + 1 < n; ++k)
      mesh_.triangles.emplace_back(polygon_[0], polygon_[k], polygon_[k + 1]);
  }

  std::string record_name(const Element& e, uint64_t i) const {
    return "element '" + e.name + "' record " + std::to_string(i) + " (0-based) of " +
           std::to_string(e.count);
  }

  // --- Binary ---
  InputError binary_error(const Element& e, uint64_t i, const unsigned char* at,
                          const std::string& what) const {
    return InputError(
        name_, record_name(e, i) + " at byte offset " + std::to_string(offset(at)) + ": " + what);
  }
  InputError binary_truncated(const Element& e, uint64_t i, const unsigned char* record,
                              const std::string& what) const {
    return InputError(name_, "truncated: element '" + e.name + "' " + std::to_string(i) + " of " +
                                 std::to_string(e.count) +
                                 " (0-based) is incomplete: the record starts at byte offset " +
                                 std::to_string(offset(record)) + " and " + what +
                                 ", but the file ends at byte " + std::to_string(size_));
  }
  size_t offset(const unsigned char* p) const { return static_cast<size_t>(p - bytes()); }
  const unsigned char* bytes() const { return reinterpret_cast<const unsigned char*>(data_); }

  // The fixed-size vertex records, all roles of scalar type T (float or double): no switch.
  template <typename T>
  void vertex_records(const Element& e, const unsigned char* p, size_t stride, bool swap) {
    size_t off[10] = {};  // by Role
    for (size_t k = 0, at = 0; k < e.properties.size(); at += size_of(e.properties[k].type), ++k)
      off[static_cast<int>(e.properties[k].role)] = at;
    const auto at = [&](Role r) { return off[static_cast<int>(r)]; };
    const size_t ox = at(Role::kX), oy = at(Role::kY), oz = at(Role::kZ);
    Vec3* pos = mesh_.positions.data();
    for (uint64_t i = 0; i < e.count; ++i) {
      const unsigned char* rec = p + i * stride;
      pos[i] = Vec3(static_cast<float>(load<T>(rec + ox, swap)),
                    static_cast<float>(load<T>(rec + oy, swap)),
                    static_cast<float>(load<T>(rec + oz, swap)));
    }
    if (h_.normals)
      for (uint64_t i = 0; i < e.count; ++i) {
        const unsigned char* rec = p + i * stride;
        mesh_.normals[i] = Vec3(static_cast<float>(load<T>(rec + at(Role::kNx), swap)),
                                static_cast<float>(load<T>(rec + at(Role::kNy), swap)),
                                static_cast<float>(load<T>(rec + at(Role::kNz), swap)));
      }
    if (h_.uvs)
      for (uint64_t i = 0; i < e.count; ++i) {
        const unsigned char* rec = p + i * stride;
        mesh_.uvs[i] = Vec2(static_cast<float>(load<T>(rec + at(Role::kU), swap)),
                            static_cast<float>(load<T>(rec + at(Role::kV), swap)));
      }
  }

  // Faces whose only property is the index list, count type C and index type I: records [i, …)
  // from p until the end, or until one that is not simply good (short, bad count or index),
  // where it stops for walk_records to say what is wrong. Returns the record reached.
  template <typename C, typename I>
  uint64_t face_records(const Element& e, uint64_t i, const unsigned char*& p,
                        const unsigned char* end, bool swap) {
    for (; i < e.count; ++i) {
      if (static_cast<size_t>(end - p) < sizeof(C)) return i;
      const int64_t n = static_cast<int64_t>(load<C>(p, swap));
      const unsigned char* items = p + sizeof(C);
      if (n < 3 || static_cast<uint64_t>(end - items) / sizeof(I) < static_cast<uint64_t>(n))
        return i;
      if (n == 3) {
        const int64_t a = static_cast<int64_t>(load<I>(items, swap)),
                      b = static_cast<int64_t>(load<I>(items + sizeof(I), swap)),
                      c = static_cast<int64_t>(load<I>(items + 2 * sizeof(I), swap));
        if (a < 0 || b < 0 || c < 0 || static_cast<uint64_t>(a) >= vertex_count_ ||
            static_cast<uint64_t>(b) >= vertex_count_ ||
            static_cast<uint64_t>(c) >= vertex_count_ ||
            mesh_.triangles.size() >= std::numeric_limits<uint32_t>::max())
          return i;
        mesh_.triangles.emplace_back(static_cast<uint32_t>(a), static_cast<uint32_t>(b),
                                     static_cast<uint32_t>(c));
      } else {
        polygon_.resize(static_cast<size_t>(n));
        for (int64_t k = 0; k < n; ++k) {
          const int64_t index = static_cast<int64_t>(load<I>(items + k * sizeof(I), swap));
          if (index < 0 || static_cast<uint64_t>(index) >= vertex_count_) return i;
          polygon_[static_cast<size_t>(k)] = static_cast<uint32_t>(index);
        }
        emit_polygon();
      }
      p = items + static_cast<size_t>(n) * sizeof(I);
    }
    return i;
  }

  template <typename C>
  uint64_t face_records_c(const Element& e, Type index, uint64_t i, const unsigned char*& p,
                          const unsigned char* end, bool swap) {
    switch (index) {
      case Type::kInt8:
        return face_records<C, int8_t>(e, i, p, end, swap);
      case Type::kUint8:
        return face_records<C, uint8_t>(e, i, p, end, swap);
      case Type::kInt16:
        return face_records<C, int16_t>(e, i, p, end, swap);
      case Type::kUint16:
        return face_records<C, uint16_t>(e, i, p, end, swap);
      case Type::kInt32:
        return face_records<C, int32_t>(e, i, p, end, swap);
      case Type::kUint32:
        return face_records<C, uint32_t>(e, i, p, end, swap);
      default:
        return i;
    }
  }

  uint64_t fast_faces(const Element& e, const unsigned char*& p, const unsigned char* end,
                      bool swap) {
    const Property& q = e.properties[0];
    switch (q.count_type) {
      case Type::kInt8:
        return face_records_c<int8_t>(e, q.type, 0, p, end, swap);
      case Type::kUint8:
        return face_records_c<uint8_t>(e, q.type, 0, p, end, swap);
      case Type::kInt16:
        return face_records_c<int16_t>(e, q.type, 0, p, end, swap);
      case Type::kUint16:
        return face_records_c<uint16_t>(e, q.type, 0, p, end, swap);
      case Type::kInt32:
        return face_records_c<int32_t>(e, q.type, 0, p, end, swap);
      case Type::kUint32:
        return face_records_c<uint32_t>(e, q.type, 0, p, end, swap);
      default:
        return 0;
    }
  }

  // Records [i, count) of an element with lists, one property at a time; every problem is
  // reported here.
  void walk_records(const Element& e, uint64_t i, bool is_vertex, const unsigned char*& p,
                    const unsigned char* end, bool swap) {
    for (; i < e.count; ++i) {
      const unsigned char* const rec = p;
      for (const Property& q : e.properties) {
        if (!q.list) {
          const size_t n = size_of(q.type);
          if (static_cast<size_t>(end - p) < n)
            throw binary_truncated(e, i, rec,
                                   "property '" + q.name + "' at byte " +
                                       std::to_string(offset(p)) + " needs " + std::to_string(n) +
                                       " bytes");
          if (is_vertex && q.role != Role::kSkip)
            store(q.role, i, static_cast<float>(load_real(p, q.type, swap)));
          p += n;
          continue;
        }
        const size_t cs = size_of(q.count_type), is = size_of(q.type);
        if (static_cast<size_t>(end - p) < cs)
          throw binary_truncated(e, i, rec,
                                 "the count of list '" + q.name + "' at byte " +
                                     std::to_string(offset(p)) + " needs " + std::to_string(cs) +
                                     " bytes");
        const int64_t count = load_int(p, q.count_type, swap);
        if (count < 0)
          throw binary_error(e, i, rec,
                             "list '" + q.name + "' has a negative count " + std::to_string(count));
        if (q.role == Role::kIndices && count < 3)
          throw binary_error(
              e, i, rec,
              "a face needs at least 3 vertex indices, this one has " + std::to_string(count));
        const unsigned char* items = p + cs;
        if (static_cast<uint64_t>(end - items) / is < static_cast<uint64_t>(count))
          throw binary_truncated(e, i, rec,
                                 "list '" + q.name + "' declares " + std::to_string(count) +
                                     " items of " + std::to_string(is) + " bytes from byte " +
                                     std::to_string(offset(items)));
        if (q.role == Role::kIndices) {
          polygon_.resize(static_cast<size_t>(count));
          for (int64_t k = 0; k < count; ++k) {
            const int64_t index = load_int(items + k * is, q.type, swap);
            if (index < 0 || static_cast<uint64_t>(index) >= vertex_count_)
              throw binary_error(e, i, rec,
                                 "item " + std::to_string(k) + " of list '" + q.name +
                                     "': " + index_problem(index));
            polygon_[static_cast<size_t>(k)] = static_cast<uint32_t>(index);
          }
          emit_polygon();
        }
        p = items + static_cast<size_t>(count) * is;
      }
    }
  }

  void read_binary() {
    const bool swap = (h_.format == Format::kBinaryBig) != host_is_big_endian();
    const unsigned char* p = bytes() + h_.data_offset;
    const unsigned char* const end = bytes() + size_;
    for (size_t ei = 0; ei < h_.elements.size(); ++ei) {
      const Element& e = h_.elements[ei];
      const bool is_vertex = static_cast<int>(ei) == h_.vertex;
      if (!e.has_list) {
        // Fixed-size records: one check for all of them, then strides.
        uint64_t stride = 0;
        for (const Property& q : e.properties) stride += size_of(q.type);
        const uint64_t left = static_cast<uint64_t>(end - p);
        if (stride != 0 && left / stride < e.count)
          throw binary_truncated(e, left / stride, p + (left / stride) * stride,
                                 "needs " + std::to_string(stride) + " bytes");
        if (is_vertex) {
          // One scalar type for every property zrak reads (float, mostly): typed loops.
          Type common = Type::kFloat32;
          bool same = true, first = true;
          for (const Property& q : e.properties) {
            if (q.role == Role::kSkip) continue;
            if (first) common = q.type;
            same = same && q.type == common;
            first = false;
          }
          if (same && common == Type::kFloat32) {
            vertex_records<float>(e, p, stride, swap);
          } else if (same && common == Type::kFloat64) {
            vertex_records<double>(e, p, stride, swap);
          } else {
            size_t at = 0;
            for (const Property& q : e.properties) {
              if (q.role != Role::kSkip)
                for (uint64_t i = 0; i < e.count; ++i)
                  store(q.role, i,
                        static_cast<float>(load_real(p + i * stride + at, q.type, swap)));
              at += size_of(q.type);
            }
          }
        }
        p += stride * e.count;
        continue;
      }
      // Records with lists. Faces of nothing but their index list (most files) go the fast way
      // up to the end or to the first record with a problem, which the general walk reports.
      uint64_t i = 0;
      if (static_cast<int>(ei) == h_.face && e.properties.size() == 1)
        i = fast_faces(e, p, end, swap);
      walk_records(e, i, is_vertex, p, end, swap);
    }
    if (p != end)
      throw InputError(name_,
                       std::to_string(end - p) +
                           " bytes of unexpected data after the last element, from byte offset " +
                           std::to_string(offset(p)) +
                           " (the header's counts or types do not match the data?)");
  }

  // --- ASCII ---
  // The cursor: p_ in [data_, data_ + size_), line_ the line p_ is on.
  const char* p_ = nullptr;
  const char* end_ = nullptr;
  long line_ = 0;

  // Skips white space and newlines up to the next value; false at the end of the file.
  bool next_record() {
    while (p_ < end_) {
      if (*p_ == '\n')
        ++line_;
      else if (!is_blank(*p_))
        return true;
      ++p_;
    }
    return false;
  }
  // Skips blanks within the line; true when a value follows on the same line.
  bool next_on_line() {
    while (p_ < end_ && is_blank(*p_)) ++p_;
    return p_ < end_ && *p_ != '\n';
  }
  std::string_view token() {
    const char* s = p_;
    while (p_ < end_ && !is_space(*p_)) ++p_;
    return std::string_view(s, static_cast<size_t>(p_ - s));
  }

  InputError ascii_error(const Element& e, uint64_t i, const std::string& what) const {
    return InputError(name_, line_, record_name(e, i) + ": " + what);
  }

  // What value `item` of property q is, for a message (item < 0: the scalar or the list's count).
  static std::string describe(const Property& q, int64_t item) {
    if (!q.list) return "property '" + q.name + "'";
    if (item < 0) return "the count of list '" + q.name + "'";
    return "item " + std::to_string(item) + " of list '" + q.name + "'";
  }

  // Moves to the next value of record i on this line, or says why there is none.
  void expect_value(const Element& e, uint64_t i, const Property& q, int64_t item) {
    if (next_on_line()) return;
    if (p_ >= end_)
      throw InputError(
          name_, "truncated: element '" + e.name + "' " + std::to_string(i) + " of " +
                     std::to_string(e.count) + " (0-based) is incomplete: the file ends (line " +
                     std::to_string(line_) + ") where " + describe(q, item) + " was expected");
    throw ascii_error(
        e, i, "the line ends where " + describe(q, item) + " was expected (a record is one line)");
  }

  // The common case of parse_int: an optional sign and at most 18 digits.
  static bool simple_int(std::string_view s, int64_t& out) {
    size_t k = 0;
    const bool negative = !s.empty() && s[0] == '-';
    if (!s.empty() && (s[0] == '-' || s[0] == '+')) k = 1;
    if (k == s.size() || s.size() - k > 18) return false;
    int64_t v = 0;
    for (; k < s.size(); ++k) {
      const unsigned d = static_cast<unsigned>(static_cast<unsigned char>(s[k])) - '0';
      if (d > 9) return false;
      v = 10 * v + d;
    }
    out = negative ? -v : v;
    return true;
  }

  int64_t parse_int(const Element& e, uint64_t i, std::string_view tok, Type t, const Property& q,
                    int64_t item) {
    int64_t fast = 0;
    if (simple_int(tok, fast)) {
      if (t == Type::kUint8   ? (fast >= 0 && fast <= UINT8_MAX)
          : t == Type::kInt32 ? (fast >= INT32_MIN && fast <= INT32_MAX)
                              : false)
        return fast;
    }
    std::string_view s = tok;
    if (s.size() > 1 && s[0] == '+' && s[1] != '-') s.remove_prefix(1);
    int64_t v = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    int64_t lo, hi;
    range_of(t, lo, hi);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size() || v < lo || v > hi)
      throw ascii_error(e, i,
                        "expected an integer of type " + std::string(name_of(t)) + " (" +
                            std::to_string(lo) + " to " + std::to_string(hi) + ") for " +
                            describe(q, item) + ", found " + quote(tok));
    return v;
  }

  float parse_real(const Element& e, uint64_t i, std::string_view tok, Type t, const Property& q,
                   int64_t item) {
    if (is_integer(t)) return static_cast<float>(parse_int(e, i, tok, t, q, item));
    std::string_view s = tok;
    if (s.size() > 1 && s[0] == '+' && s[1] != '-') s.remove_prefix(1);
    const char* const last = s.data() + s.size();
    if (t == Type::kFloat32) {
      float f = 0.0f;
      const auto r = std::from_chars(s.data(), last, f);
      if (r.ec == std::errc() && r.ptr == last) return f;
      if (r.ec != std::errc::result_out_of_range || r.ptr != last) bad_real(e, i, tok, t, q, item);
    } else {
      double d = 0.0;
      const auto r = std::from_chars(s.data(), last, d);
      if (r.ec == std::errc() && r.ptr == last) return static_cast<float>(d);
      if (r.ec != std::errc::result_out_of_range || r.ptr != last) bad_real(e, i, tok, t, q, item);
    }
    // Out of range: strtod gives +-HUGE_VAL (validate_mesh reports it) or 0 for an underflow.
    const std::string copy(s);
    return static_cast<float>(std::strtod(copy.c_str(), nullptr));
  }

  [[noreturn]] void bad_real(const Element& e, uint64_t i, std::string_view tok, Type t,
                             const Property& q, int64_t item) {
    throw ascii_error(e, i,
                      "expected a number of type " + std::string(name_of(t)) + " for " +
                          describe(q, item) + ", found " + quote(tok));
  }

  void read_ascii() {
    p_ = data_ + h_.data_offset;
    end_ = data_ + size_;
    line_ = h_.lines + 1;
    for (size_t ei = 0; ei < h_.elements.size(); ++ei) {
      const Element& e = h_.elements[ei];
      if (e.properties.empty()) continue;  // records of nothing: nothing on the page
      const bool is_vertex = static_cast<int>(ei) == h_.vertex;
      for (uint64_t i = 0; i < e.count; ++i) {
        if (!next_record())
          throw InputError(name_, "truncated: element '" + e.name + "' " + std::to_string(i) +
                                      " of " + std::to_string(e.count) +
                                      " (0-based) is missing: the file ends at line " +
                                      std::to_string(line_));
        for (size_t k = 0; k < e.properties.size(); ++k) {
          const Property& q = e.properties[k];
          if (k > 0) expect_value(e, i, q, -1);
          if (!q.list) {
            const float v = parse_real(e, i, token(), q.type, q, -1);
            if (is_vertex && q.role != Role::kSkip) store(q.role, i, v);
            continue;
          }
          const int64_t count = parse_int(e, i, token(), q.count_type, q, -1);
          if (count < 0)
            throw ascii_error(
                e, i, "list '" + q.name + "' has a negative count " + std::to_string(count));
          // Each item takes at least a separator and a character: a larger count is a cut file.
          if (static_cast<uint64_t>(count) > static_cast<uint64_t>(end_ - p_) / 2)
            throw InputError(name_, "truncated: element '" + e.name + "' " + std::to_string(i) +
                                        " of " + std::to_string(e.count) +
                                        " (0-based) is incomplete: list '" + q.name + "' (line " +
                                        std::to_string(line_) + ") declares " +
                                        std::to_string(count) + " items, but only " +
                                        std::to_string(end_ - p_) + " bytes are left");
          if (q.role == Role::kIndices) {
            if (count < 3)
              throw ascii_error(
                  e, i,
                  "a face needs at least 3 vertex indices, this one has " + std::to_string(count));
            polygon_.resize(static_cast<size_t>(count));
            for (int64_t j = 0; j < count; ++j) {
              expect_value(e, i, q, j);
              const int64_t index = parse_int(e, i, token(), q.type, q, j);
              if (index < 0 || static_cast<uint64_t>(index) >= vertex_count_)
                throw ascii_error(e, i, describe(q, j) + ": " + index_problem(index));
              polygon_[static_cast<size_t>(j)] = static_cast<uint32_t>(index);
            }
            emit_polygon();
          } else {
            for (int64_t j = 0; j < count; ++j) {
              expect_value(e, i, q, j);
              parse_real(e, i, token(), q.type, q, j);
            }
          }
        }
        if (next_on_line())
          throw ascii_error(e, i,
                            "more values than its " + std::to_string(e.properties.size()) +
                                " properties declare (found " + quote(token()) +
                                "; a record is one line)");
      }
    }
    if (next_record())
      throw InputError(name_, line_, "unexpected data after the last element: " + quote(token()));
  }

  const std::string& name_;
  const char* data_;
  size_t size_;
  const Header& h_;
  uint64_t vertex_count_ = 0;
  Mesh mesh_;
  std::vector<uint32_t> polygon_;
};

// --- Smooth normals ------------------------------------------------------------------------

uint64_t position_hash(const Vec3& p) {
  uint32_t b[3];
  for (int k = 0; k < 3; ++k) {
    const float f = p[k] + 0.0f;  // -0 and +0 are one position
    std::memcpy(&b[k], &f, 4);
  }
  // MurmurHash3's 64-bit finaliser over the three words.
  uint64_t h = (uint64_t(b[0]) << 32 | b[1]) ^ (uint64_t(b[2]) * 0x9E3779B97F4A7C15ull);
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ull;
  return h ^ (h >> 33);
}

// Sets every vertex normal to the normalised sum of the unit normals of the non-degenerate
// triangles at its position (vertices at exactly the same position pooled); a vertex no such
// triangle touches is never hit and gets (0, 0, 1).
void smooth_normals(Mesh& mesh) {
  const size_t nv = mesh.positions.size();
  // rep[i]: the first vertex with i's position. An open-addressing table of vertex ids + 1.
  std::vector<uint32_t> rep(nv);
  size_t cap = 16;
  while (cap < 2 * nv) cap *= 2;
  // Each entry: the hash's high half, then the vertex id + 1 (0: empty), so that most
  // mismatches are seen without reading the other position.
  std::vector<uint64_t> table(cap, 0);
  for (size_t i = 0; i < nv; ++i) {
    const Vec3& p = mesh.positions[i];
    const uint64_t hash = position_hash(p);
    const uint64_t tag = hash & 0xffffffff00000000ull;
    size_t slot = hash & (cap - 1);
    for (;;) {
      const uint64_t t = table[slot];
      if (t == 0) {
        table[slot] = tag | (i + 1);
        rep[i] = static_cast<uint32_t>(i);
        break;
      }
      const uint32_t other = static_cast<uint32_t>(t) - 1;
      if ((t & 0xffffffff00000000ull) == tag && mesh.positions[other] == p) {
        rep[i] = other;
        break;
      }
      slot = (slot + 1) & (cap - 1);
    }
  }
  table = std::vector<uint64_t>();

  std::vector<Vec3> sum(nv, Vec3(0.0f));
  std::vector<uint8_t> touched(nv, 0);
  for (const glm::uvec3& t : mesh.triangles) {
    const DVec3 a(mesh.positions[t[0]]), b(mesh.positions[t[1]]), c(mesh.positions[t[2]]);
    const DVec3 e1 = b - a, e2 = c - a;
    const DVec3 n = glm::cross(e1, e2);
    const double n2 = glm::dot(n, n);
    // is_degenerate's test (mesh.h): such a triangle is never hit and has no direction.
    if (!std::isfinite(n2) || n2 <= 1e-12 * glm::dot(e1, e1) * glm::dot(e2, e2)) continue;
    const Vec3 unit(n * (1.0 / std::sqrt(n2)));
    for (int k = 0; k < 3; ++k) {
      sum[rep[t[k]]] += unit;
      touched[rep[t[k]]] = 1;
    }
  }
  // Where the sum cancels (two copies of a triangle facing opposite ways, as scans have), the
  // vertex takes its largest triangle's normal, as validate_mesh's repair would.
  std::vector<uint32_t> cancelled;
  for (size_t i = 0; i < nv; ++i)
    if (rep[i] == i && touched[i] && !(glm::dot(sum[i], sum[i]) > 1e-20f)) {
      touched[i] = 2;
      sum[i] = Vec3(0.0f);
      cancelled.push_back(static_cast<uint32_t>(i));
    }
  if (!cancelled.empty()) {
    std::vector<double> largest(nv, 0.0);
    for (const glm::uvec3& t : mesh.triangles)
      for (int k = 0; k < 3; ++k) {
        const uint32_t r = rep[t[k]];
        if (touched[r] != 2) continue;
        const DVec3 a(mesh.positions[t[0]]);
        const DVec3 n =
            glm::cross(DVec3(mesh.positions[t[1]]) - a, DVec3(mesh.positions[t[2]]) - a);
        const double n2 = glm::dot(n, n);
        if (std::isfinite(n2) && n2 > largest[r]) {
          largest[r] = n2;
          sum[r] = Vec3(n / std::sqrt(n2));
        }
      }
  }
  mesh.normals.assign(nv, Vec3(0.0f));
  for (size_t i = 0; i < nv; ++i) {
    const Vec3& s = sum[rep[i]];
    const float len2 = glm::dot(s, s);
    if (!touched[rep[i]])
      mesh.normals[i] = Vec3(0.0f, 0.0f, 1.0f);
    else if (len2 > 1e-20f)
      mesh.normals[i] = s / std::sqrt(len2);
  }
}

}  // namespace

Mesh read_ply_memory(const std::string& name, const char* data, size_t size) {
  if (size == 0) throw InputError(name, "contains no triangles (the file is empty)");
  const Header h = parse_header(name, data, size);
  Mesh mesh = Reader(name, data, size, h).run();
  if (mesh.triangles.empty())
    throw InputError(
        name, h.face < 0 ? "contains no triangles (the file has no 'face' element: a point cloud?)"
                         : "contains no triangles (its 'face' element is empty)");
  if (!h.normals) smooth_normals(mesh);
  validate_mesh(mesh);
  return mesh;
}

Mesh read_ply(const std::string& path) {
  const std::vector<char> bytes = read_file(path);  // the read root, a directory, a pipe
  return read_ply_memory(path, bytes.data(), bytes.size());
}

}  // namespace zrak

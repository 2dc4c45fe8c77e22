// zrak's PLY reader (host/scene/ply_reader.h): the three formats, any element and property
// layout, triangulation, skipped data, and an InputError for every malformed file.
#include "host/scene/ply_reader.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "host/core/check.h"
#include "host/scene/mesh.h"
#include "host/scene/model.h"
#include "tests/support/input_error.h"
#include "tests/support/temp_dir.h"

using zrak::Mesh;
using zrak::Vec3;
using zrak::test::input_error;
using zrak::test::TempDir;

namespace {

// --- A PLY writer for the tests ------------------------------------------------------------

enum class Format { kAscii, kLittle, kBig };
const Format kFormats[] = {Format::kAscii, Format::kLittle, Format::kBig};

const char* format_line(Format f) {
  switch (f) {
    case Format::kAscii:
      return "format ascii 1.0";
    case Format::kLittle:
      return "format binary_little_endian 1.0";
    case Format::kBig:
      return "format binary_big_endian 1.0";
  }
  return "";
}

struct Prop {
  std::string type;  // the scalar, or each list item
  std::string name;
  std::string count_type;  // non-empty: a list with this count type
};

struct Elem {
  std::string name;
  std::vector<Prop> props;
  std::vector<std::vector<std::vector<double>>> records;  // record → property → values
};

size_t type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "double" || t == "float64") return 8;
  return 4;
}

void put(std::string& out, const std::string& t, double v, bool big) {
  unsigned char b[8];
  const size_t n = type_size(t);
  auto raw = [&](auto x) { std::memcpy(b, &x, sizeof x); };
  if (t == "char" || t == "int8")
    raw(static_cast<int8_t>(v));
  else if (t == "uchar" || t == "uint8")
    raw(static_cast<uint8_t>(v));
  else if (t == "short" || t == "int16")
    raw(static_cast<int16_t>(v));
  else if (t == "ushort" || t == "uint16")
    raw(static_cast<uint16_t>(v));
  else if (t == "int" || t == "int32")
    raw(static_cast<int32_t>(v));
  else if (t == "uint" || t == "uint32")
    raw(static_cast<uint32_t>(v));
  else if (t == "float" || t == "float32")
    raw(static_cast<float>(v));
  else
    raw(v);
  // The tests run on little-endian hosts (as mesh_test.cpp's .tri writer says).
  for (size_t i = 0; i < n; ++i) out += static_cast<char>(b[big ? n - 1 - i : i]);
}

std::string ascii_value(const std::string& t, double v) {
  std::ostringstream s;
  if (t == "float" || t == "float32")
    s.precision(9), s << static_cast<float>(v);
  else
    s.precision(17), s << v;
  return s.str();
}

std::string header(const std::vector<Elem>& elems, Format f, const std::string& eol = "\n",
                   const std::string& extra = "") {
  std::string h = "ply" + eol + format_line(f) + eol + extra;
  for (const Elem& e : elems) {
    h += "element " + e.name + " " + std::to_string(e.records.size()) + eol;
    for (const Prop& p : e.props)
      h += p.count_type.empty()
               ? "property " + p.type + " " + p.name + eol
               : "property list " + p.count_type + " " + p.type + " " + p.name + eol;
  }
  return h + "end_header" + eol;
}

std::string body(const std::vector<Elem>& elems, Format f, const std::string& eol = "\n") {
  std::string out;
  for (const Elem& e : elems)
    for (const auto& rec : e.records) {
      std::string line;
      for (size_t k = 0; k < e.props.size(); ++k) {
        const Prop& p = e.props[k];
        const std::vector<double>& values = rec[k];
        if (f == Format::kAscii) {
          if (!p.count_type.empty()) line += std::to_string(values.size()) + " ";
          for (double v : values) line += ascii_value(p.type, v) + " ";
        } else {
          if (!p.count_type.empty())
            put(out, p.count_type, static_cast<double>(values.size()), f == Format::kBig);
          for (double v : values) put(out, p.type, v, f == Format::kBig);
        }
      }
      if (f == Format::kAscii) out += line + eol;
    }
  return out;
}

std::string ply(const std::vector<Elem>& elems, Format f, const std::string& eol = "\n",
                const std::string& extra = "") {
  return header(elems, f, eol, extra) + body(elems, f, eol);
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// The test mesh: seven vertices, a triangle, a quad and a pentagon (six triangles).
const std::vector<Vec3> kPositions = {{0, 0, 0},
                                      {1, 0, 0},
                                      {1, 1, 0},
                                      {0, 1, 0},
                                      {0.5f, 1.5f, 0.25f},
                                      {-2.75f, 0.1f, 1e-3f},
                                      {12345.678f, -0.5f, 3.0f}};
const std::vector<std::vector<double>> kFaces = {{0, 1, 5}, {0, 1, 2, 3}, {3, 2, 4, 6, 5}};
const std::vector<glm::uvec3> kTriangles = {{0, 1, 5}, {0, 1, 2}, {0, 2, 3},
                                            {3, 2, 4}, {3, 4, 6}, {3, 6, 5}};

Vec3 normal_of(size_t i) {
  return glm::normalize(Vec3(0.1f * float(i), 1.0f, 0.5f - 0.2f * float(i)));
}
zrak::Vec2 uv_of(size_t i) { return zrak::Vec2(0.125f * float(i), 1.0f - 0.0625f * float(i)); }

// The vertex element with properties in `order` (names from x y z nx ny nz u v), of `type`.
Elem vertices(const std::vector<std::string>& order, const std::string& type = "float") {
  Elem e{"vertex", {}, {}};
  for (const std::string& n : order) e.props.push_back({type, n, ""});
  for (size_t i = 0; i < kPositions.size(); ++i) {
    std::vector<std::vector<double>> rec;
    for (const std::string& n : order) {
      double v = 0;
      if (n == "x") v = kPositions[i].x;
      if (n == "y") v = kPositions[i].y;
      if (n == "z") v = kPositions[i].z;
      if (n == "nx") v = normal_of(i).x;
      if (n == "ny") v = normal_of(i).y;
      if (n == "nz") v = normal_of(i).z;
      if (n == "u" || n == "s" || n == "texture_u") v = uv_of(i).x;
      if (n == "v" || n == "t" || n == "texture_v") v = uv_of(i).y;
      rec.push_back({v});
    }
    e.records.push_back(rec);
  }
  return e;
}

Elem faces(const std::string& count_type = "uchar", const std::string& index_type = "int",
           const std::string& name = "vertex_indices") {
  Elem e{"face", {{index_type, name, count_type}}, {}};
  for (const auto& f : kFaces) e.records.push_back({f});
  return e;
}

Mesh read(const std::string& bytes, const std::string& name = "test.ply") {
  // An exact-size heap copy: a read past the end is a read past the allocation.
  std::unique_ptr<char[]> copy(new char[bytes.size() + 1]);
  std::memcpy(copy.get(), bytes.data(), bytes.size());
  return zrak::read_ply_memory(name, copy.get(), bytes.size());
}

std::string error_of(const std::string& bytes, const std::string& name = "bad.ply") {
  return input_error([&] { read(bytes, name); });
}

void check_same(const Mesh& a, const Mesh& b) {
  CHECK(a.positions == b.positions);
  CHECK(a.normals == b.normals);
  CHECK(a.uvs == b.uvs);
  CHECK(a.triangles == b.triangles);
  CHECK(a.degenerate_count == b.degenerate_count);
}

void check_test_mesh(const Mesh& m, bool with_normals, bool with_uvs) {
  CHECK(m.positions == kPositions);
  CHECK(m.triangles == kTriangles);
  REQUIRE(m.normals.size() == kPositions.size());
  if (with_normals)
    for (size_t i = 0; i < kPositions.size(); ++i) CHECK(m.normals[i] == normal_of(i));
  if (with_uvs) {
    REQUIRE(m.uvs.size() == kPositions.size());
    for (size_t i = 0; i < kPositions.size(); ++i) CHECK(m.uvs[i] == uv_of(i));
  } else {
    CHECK(m.uvs.empty());
  }
}

const std::vector<std::string> kXyz = {"x", "y", "z"};
const std::vector<std::string> kAll = {"x", "y", "z", "nx", "ny", "nz", "u", "v"};

}  // namespace

// --- What is read --------------------------------------------------------------------------

TEST_CASE("PLY: the same mesh as ascii, binary little- and big-endian reads identically",
          "[scene][ply]") {
  for (const auto& props : {kXyz, kAll}) {
    const bool full = props.size() == kAll.size();
    const Mesh ascii = read(ply({vertices(props), faces()}, Format::kAscii));
    check_test_mesh(ascii, full, full);
    for (Format f : {Format::kLittle, Format::kBig}) {
      const Mesh binary = read(ply({vertices(props), faces()}, f));
      check_same(ascii, binary);
    }
    CHECK(ascii.source == "test.ply");
  }
}

TEST_CASE("PLY: polygons become fans in face order, vertices stay as in the file", "[scene][ply]") {
  Elem v = vertices(kXyz);
  v.records.push_back({{7}, {7}, {7}});  // an unused vertex: kept, one Mesh vertex per PLY vertex
  const Mesh m = read(ply({v, faces()}, Format::kLittle));
  CHECK(m.triangles == kTriangles);  // (0 1 5) (0 1 2)(0 2 3) (3 2 4)(3 4 6)(3 6 5)
  CHECK(m.positions.size() == 8);
  CHECK(m.positions[7] == Vec3(7.0f));
  CHECK(m.normals[7] == Vec3(0, 0, 1));  // untouched by any triangle: never hit
}

TEST_CASE("PLY: properties in any order, of any scalar type, and the texture coordinate names",
          "[scene][ply]") {
  const Mesh plain = read(ply({vertices(kAll), faces()}, Format::kAscii));
  for (Format f : kFormats) {
    CAPTURE(format_line(f));
    check_same(plain,
               read(ply({vertices({"v", "nz", "x", "u", "ny", "z", "nx", "y"}), faces()}, f)));
    for (const auto& names :
         {std::vector<std::string>{"x", "y", "z", "nx", "ny", "nz", "s", "t"},
          std::vector<std::string>{"texture_v", "x", "y", "z", "nx", "ny", "nz", "texture_u"}})
      check_same(plain, read(ply({vertices(names), faces()}, f)));
    // Doubles: each value rounded to the nearest float, as a float file would have it.
    check_same(plain, read(ply({vertices(kAll, "double"), faces()}, f)));
    check_same(plain, read(ply({vertices(kAll, "float64"), faces()}, f)));
  }
  // Mixed types in one record (float, double, float64; the general path, not the typed loops).
  Elem mixed = vertices(kXyz);
  mixed.props[1].type = "double";
  mixed.props[2].type = "float64";
  mixed.props.push_back({"uchar", "alpha", ""});
  for (auto& r : mixed.records) r.push_back({128});
  const Mesh plain_xyz = read(ply({vertices(kXyz), faces()}, Format::kAscii));
  for (Format f : kFormats) check_same(plain_xyz, read(ply({mixed, faces()}, f)));
  // A double that is no float: rounded once, to nearest.
  Elem v = vertices(kXyz, "double");
  v.records[1][0] = {0.1};
  const Mesh d = read(ply({v, faces()}, Format::kBig));
  CHECK(d.positions[1].x == 0.1f);
  // Integer positions (a voxel grid, say) are positions too.
  Elem ints = vertices(kXyz, "int");
  for (auto& r : ints.records)
    for (auto& p : r) p[0] = std::round(p[0]);
  const Mesh i = read(ply({ints, faces()}, Format::kLittle));
  CHECK(i.positions[6] == Vec3(12346, -1, 3));  // std::round(-0.5) = -1
}

TEST_CASE("PLY: face lists with any integer count and index types, either property name",
          "[scene][ply]") {
  const std::vector<std::string> counts = {"uchar", "char", "ushort", "short",
                                           "int",   "uint", "uint8",  "int32"};
  const std::vector<std::string> indices = {"uchar", "char", "ushort", "short", "int",
                                            "uint",  "int8", "uint16", "uint32"};
  for (Format f : kFormats)
    for (const std::string& c : counts)
      for (const std::string& i : indices) {
        CAPTURE(format_line(f), c, i);
        const Mesh m = read(ply({vertices(kXyz), faces(c, i)}, f));
        CHECK(m.triangles == kTriangles);
      }
  for (Format f : kFormats)
    CHECK(read(ply({vertices(kXyz), faces("uchar", "int", "vertex_index")}, f)).triangles ==
          kTriangles);
}

TEST_CASE("PLY: unknown elements and properties are read past, lists included", "[scene][ply]") {
  const Mesh plain = read(ply({vertices(kAll), faces()}, Format::kAscii));
  // Vertex and face with extra scalars and lists of every kind around the known ones.
  Elem v = vertices(kAll);
  v.props.insert(v.props.begin(), {"uchar", "red", ""});
  v.props.insert(v.props.begin() + 4, {"double", "confidence", ""});
  v.props.push_back({"float", "weights", "ushort"});
  v.props.push_back({"short", "flags", ""});
  for (size_t i = 0; i < v.records.size(); ++i) {
    auto& r = v.records[i];
    r.insert(r.begin(), {200});
    r.insert(r.begin() + 4, {0.25 * double(i)});
    r.push_back(std::vector<double>(i % 3, 1.5));  // 0, 1 or 2 weights
    r.push_back({-3});
  }
  Elem f = faces();
  f.props.insert(f.props.begin(), {"uchar", "flags", ""});
  f.props.push_back({"float", "texcoord", "uchar"});
  for (size_t i = 0; i < f.records.size(); ++i) {
    f.records[i].insert(f.records[i].begin(), {1});
    f.records[i].push_back(std::vector<double>(2 * f.records[i][1].size(), 0.5));
  }
  // Elements of their own before, between and after.
  Elem before{"camera",
              {{"float", "view_px", ""}, {"int", "tags", "int"}, {"double", "view_py", ""}},
              {{{1.0}, {5, 6, 7}, {2.0}}, {{3.0}, {}, {4.0}}}};
  Elem between{"edge",
               {{"int", "vertex1", ""}, {"int", "vertex2", ""}, {"uchar", "red", ""}},
               {{{0}, {1}, {255}}, {{1}, {2}, {0}}, {{2}, {3}, {7}}}};
  Elem after{"material",
             {{"uchar", "ambient_red", ""}, {"double", "rest", "uint"}},
             {{{9}, {1, 2, 3, 4}}}};
  Elem empty{"nothing", {}, {{}, {}}};  // records of no properties take no bytes
  for (Format fmt : kFormats) {
    CAPTURE(format_line(fmt));
    check_same(plain, read(ply({before, v, between, f, after, empty}, fmt)));
    check_same(plain, read(ply({f, empty, after, v, before}, fmt)));  // faces before their vertices
  }
}

TEST_CASE("PLY: CRLF line ends, comments and obj_info lines", "[scene][ply]") {
  const Mesh plain = read(ply({vertices(kAll), faces()}, Format::kAscii));
  const std::string extra = "comment made by a test\r\nobj_info a line of its own\r\n";
  for (Format f : kFormats) {
    CAPTURE(format_line(f));
    check_same(plain, read(ply({vertices(kAll), faces()}, f, "\r\n", extra)));
  }
  // A comment before the format line, a tab between words.
  check_same(plain, read("ply\ncomment first\nformat\tascii 1.0\n" +
                         header({vertices(kAll), faces()}, Format::kAscii).substr(21) +
                         body({vertices(kAll), faces()}, Format::kAscii)));
}

TEST_CASE("PLY: ascii reads nan and inf, which validate_mesh reports as for every mesh",
          "[scene][ply]") {
  Elem v = vertices(kXyz);
  std::string text = ply({v, faces()}, Format::kAscii);
  const std::string nan_line = "nan 0 0";
  text.replace(text.find("1 0 0"), 5, nan_line);
  CHECK_THAT(error_of(text),
             Catch::Contains("bad.ply: vertex 1 (0-based) has a non-finite coordinate"));
  // A double too large for a float is infinite as a float: the same error, not a crash.
  Elem d = vertices(kXyz, "double");
  d.records[2][1] = {1e300};
  CHECK_THAT(error_of(ply({d, faces()}, Format::kLittle)),
             Catch::Contains("vertex 2 (0-based) has a non-finite coordinate"));
  // A NaN normal is recomputed (validate_mesh's rule), not an error.
  Elem n = vertices({"x", "y", "z", "nx", "ny", "nz"});
  n.records[0][3] = {std::nan("")};
  const Mesh m = read(ply({n, faces()}, Format::kBig));
  CHECK(std::abs(glm::length(m.normals[0]) - 1.0f) < 1e-6f);
}

// --- Normals -------------------------------------------------------------------------------

TEST_CASE("PLY: without normals in the file, smooth normals from the unit triangle normals",
          "[scene][ply]") {
  // A roof: two triangles meeting at the ridge v0-v1, one rising 45 degrees, the other 60.
  const float s = std::sqrt(3.0f);
  Elem v{"vertex",
         {{"float", "x", ""}, {"float", "y", ""}, {"float", "z", ""}},
         {{{0}, {0}, {0}},
          {{1}, {0}, {0}},
          {{0}, {-1}, {-1}},
          {{1}, {1}, {-s}},
          // v4, v5: copies of v0 and v1 whose third triangle hangs below the ridge
          {{0}, {0}, {0}},
          {{1}, {0}, {0}},
          {{0.5}, {0}, {-3}}}};
  Elem f{"face", {{"int", "vertex_indices", "uchar"}}, {{{0, 2, 1}}, {{0, 1, 3}}, {{5, 4, 6}}}};
  const Mesh m = read(ply({v, f}, Format::kAscii));
  const Vec3 n0 = glm::normalize(glm::cross(Vec3(0, -1, -1), Vec3(1, 0, 0)));  // (0, -1, 1)/√2
  const Vec3 n1 = glm::normalize(glm::cross(Vec3(1, 0, 0), Vec3(1, 1, -s)));   // (0, √3, 1)/2
  const Vec3 n2 = glm::normalize(glm::cross(Vec3(-1, 0, 0), Vec3(-0.5f, 0, -3)));
  const Vec3 ridge = glm::normalize(n0 + n1 + n2);  // v0, v1, v4, v5: one position each pair
  for (int i : {0, 1, 4, 5}) {
    CAPTURE(i);
    CHECK(glm::length(m.normals[i] - ridge) < 1e-6f);
  }
  CHECK(glm::length(m.normals[2] - n0) < 1e-6f);
  CHECK(glm::length(m.normals[3] - n1) < 1e-6f);
  CHECK(glm::length(m.normals[6] - n2) < 1e-6f);
  // Not area weighted: scaling one triangle changes nothing at the ridge.
  v.records[3] = {{10}, {10}, {-10 * s}};
  const Mesh big = read(ply({v, f}, Format::kLittle));
  CHECK(glm::length(big.normals[0] - ridge) < 1e-5f);
}

TEST_CASE("PLY: a degenerate triangle adds nothing to the normals and is counted", "[scene][ply]") {
  Elem v{"vertex",
         {{"float", "x", ""}, {"float", "y", ""}, {"float", "z", ""}},
         {{{0}, {0}, {0}}, {{1}, {0}, {0}}, {{0}, {1}, {0}}, {{2}, {0}, {0}}}};
  Elem f{"face",
         {{"int", "vertex_indices", "uchar"}},
         {{{0, 1, 2}}, {{0, 1, 3}}}};  // the second is a line
  const Mesh m = read(ply({v, f}, Format::kAscii));
  CHECK(m.degenerate_count == 1);
  CHECK(m.normals[0] == Vec3(0, 0, 1));
  CHECK(m.normals[3] == Vec3(0, 0, 1));  // only in the degenerate one: never hit
}

// --- load_mesh and load_model --------------------------------------------------------------

TEST_CASE("PLY: load_mesh and load_model read PLYs with zrak's reader", "[scene][ply]") {
  TempDir dir;
  const std::string path = dir.file("Mesh.PLY");  // the extension in any case
  write_bytes(path, ply({vertices(kAll), faces()}, Format::kBig));
  const Mesh m = zrak::load_mesh(path);
  check_same(m, read(ply({vertices(kAll), faces()}, Format::kAscii)));
  CHECK(m.source == path);
  CHECK(zrak::read_ply(path).triangles == kTriangles);

  zrak::Scene scene;
  const size_t before = scene.materials.size();
  const zrak::MeshObject o = zrak::load_model(path, scene);
  CHECK(o.name == "Mesh");
  check_same(o.mesh, m);
  REQUIRE(scene.materials.size() == before + 1);
  CHECK(o.triangle_material ==
        std::vector<uint32_t>(kTriangles.size(), static_cast<uint32_t>(before)));
  // What Assimp's PLY importer gave every PLY, through from_phong: white, ks 1.
  const zrak::Material& mat = scene.materials[before];
  CHECK(mat.name == "Mesh.PLY:");
  CHECK(mat.color.constant == Vec3(1.0f));
  CHECK(mat.ks.constant.x == 1.0f);
  CHECK(mat.kt.constant.x == 0.0f);

  // Out-of-range indices crash Assimp 5.2; here they are an InputError from load_mesh and
  // load_model.
  Elem f = faces();
  f.records[2][0][3] = 7;
  write_bytes(path, ply({vertices(kXyz), f}, Format::kLittle));
  CHECK_THAT(input_error([&] { zrak::load_mesh(path); }),
             Catch::StartsWith(path + ": element 'face' record 2"));
  CHECK_THAT(input_error([&] { zrak::load_model(path, scene); }),
             Catch::Contains("vertex index 7 is out of range"));

  // All triangles degenerate: read, but load_mesh refuses it as for every format.
  Elem flat{"vertex",
            {{"float", "x", ""}, {"float", "y", ""}, {"float", "z", ""}},
            {{{0}, {0}, {0}}, {{1}, {0}, {0}}, {{2}, {0}, {0}}}};
  Elem one{"face", {{"int", "vertex_indices", "uchar"}}, {{{0, 1, 2}}}};
  write_bytes(path, ply({flat, one}, Format::kAscii));
  CHECK(zrak::read_ply(path).degenerate_count == 1);
  CHECK_THAT(input_error([&] { zrak::load_mesh(path); }), Catch::Contains("degenerate"));

  CHECK_THAT(input_error([&] { zrak::load_mesh(dir.file("none.ply")); }),
             Catch::Contains("cannot open file"));
  CHECK_THAT(input_error([&] { zrak::read_ply(dir.file("none.ply")); }),
             Catch::Contains("none.ply: cannot open file"));
  write_bytes(path, "");
  CHECK_THAT(input_error([&] { zrak::load_mesh(path); }), Catch::Contains("contains no triangles"));
}

TEST_CASE("PLY: the bunny and the dragon load whole, with their vertex counts", "[scene][ply]") {
  const Mesh bunny = zrak::read_ply(ZRAK_SOURCE_DIR "/scenes/bunny/bun_zipper.ply");
  CHECK(bunny.triangle_count() == 69451);
  CHECK(bunny.positions.size() == 35947);  // the header's count: JoinIdenticalVertices is gone
  const Mesh dragon = zrak::read_ply(ZRAK_TEST_DATA_DIR "/dragon/dragon_vrip_res2.ply");
  CHECK(dragon.triangle_count() == 202520);
  CHECK(dragon.positions.size() == 100250);
  for (const Mesh* m : {&bunny, &dragon}) {
    size_t bad = 0;
    for (const Vec3& n : m->normals) bad += std::abs(glm::length(n) - 1.0f) > 1e-5f;
    CHECK(bad == 0);
  }
}

// --- Malformed files -----------------------------------------------------------------------

namespace {

const std::string kGood = ply({vertices(kXyz), faces()}, Format::kAscii);
const std::string kGoodBinary = ply({vertices(kXyz), faces()}, Format::kLittle);

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("PLY: malformed headers are InputErrors naming the file and the line", "[scene][ply]") {
  CHECK_THAT(error_of("plx\nformat ascii 1.0\n"), Catch::StartsWith("bad.ply:1: not a PLY file"));
  CHECK_THAT(error_of("ply"), Catch::StartsWith("bad.ply:1: "));
  CHECK_THAT(error_of(kGood.substr(0, 60)),
             Catch::Matches("bad\\.ply:[0-9]+: the header .*(end_header|cut off).*"));
  CHECK_THAT(error_of(header({vertices(kXyz)}, Format::kAscii).substr(0, 85)),
             Catch::Contains("truncated file"));
  CHECK_THAT(error_of(replaced(kGood, "end_header\n", "")), Catch::StartsWith("bad.ply:"));
  CHECK_THAT(error_of(replaced(kGood, "format ascii 1.0", "format binary_middle_endian 1.0")),
             Catch::StartsWith("bad.ply:2: unknown PLY format 'binary_middle_endian'"));
  CHECK_THAT(error_of(replaced(kGood, "format ascii 1.0", "format ascii 2.0")),
             Catch::StartsWith("bad.ply:2: unsupported PLY version"));
  CHECK_THAT(error_of(replaced(kGood, "format ascii 1.0", "format ascii")),
             Catch::StartsWith("bad.ply:2: expected 'format"));
  CHECK_THAT(error_of(replaced(kGood, "format ascii 1.0\n", "")),
             Catch::StartsWith("bad.ply:2: an 'element' line before the 'format' line"));
  CHECK_THAT(error_of(replaced(kGood, "property float x\n", "")),
             Catch::StartsWith("bad.ply:3: element 'vertex' has no property 'x'"));
  CHECK_THAT(error_of(replaced(kGood, "property float y", "property float16 y")),
             Catch::StartsWith("bad.ply:5: unknown property type 'float16'"));
  CHECK_THAT(error_of(replaced(kGood, "property list uchar int", "property list float int")),
             Catch::StartsWith("bad.ply:8: a list's count type must be an integer type"));
  CHECK_THAT(error_of(replaced(kGood, "property list uchar int", "property list uchar half")),
             Catch::StartsWith("bad.ply:8: unknown list item type 'half'"));
  CHECK_THAT(
      error_of(replaced(kGood, "property list uchar int", "property list uchar float")),
      Catch::StartsWith("bad.ply:8: face property 'vertex_indices' must list an integer type"));
  CHECK_THAT(error_of(replaced(kGood, "property list uchar int vertex_indices",
                               "property int vertex_indices")),
             Catch::StartsWith("bad.ply:8: face property 'vertex_indices' must be a list"));
  CHECK_THAT(error_of(replaced(kGood, "vertex_indices", "corners")),
             Catch::StartsWith("bad.ply:7: element 'face' has no list property 'vertex_indices'"));
  CHECK_THAT(error_of(replaced(kGood, "element vertex 7", "element vertex seven")),
             Catch::StartsWith("bad.ply:3: expected 'element NAME COUNT'"));
  CHECK_THAT(error_of(replaced(kGood, "element vertex 7", "element vertex -7")),
             Catch::StartsWith("bad.ply:3: expected 'element NAME COUNT'"));
  CHECK_THAT(
      error_of(replaced(kGood, "element vertex 7", "element vertex 99999999999999999999999")),
      Catch::StartsWith("bad.ply:3: expected 'element NAME COUNT'"));
  CHECK_THAT(
      error_of(replaced(kGood, "property float y\n", "property float y\nproperty float y\n")),
      Catch::StartsWith("bad.ply:6: element 'vertex' has a second property 'y'"));
  CHECK_THAT(
      error_of(replaced(kGood, "property float z\n", "property float z\nproperty float nx\n")),
      Catch::StartsWith("bad.ply:3: element 'vertex' has only some of the normal properties"));
  CHECK_THAT(
      error_of(replaced(kGood, "property float z\n", "property float z\nproperty float u\n")),
      Catch::StartsWith("bad.ply:3: element 'vertex' has the texture coordinate 'u' without 'v'"));
  CHECK_THAT(
      error_of(replaced(kGood, "element vertex 7\n", "property float w\nelement vertex 7\n")),
      Catch::StartsWith("bad.ply:3: a 'property' line before any 'element' line"));
  CHECK_THAT(error_of(replaced(kGood, "end_header", "end header")),
             Catch::StartsWith("bad.ply:9: unexpected header line 'end header'"));
  CHECK_THAT(error_of(replaced(kGood, "element face 3", "element vertex 3")),
             Catch::StartsWith("bad.ply:7: a second element 'vertex'"));
  CHECK_THAT(error_of("ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int "
                      "vertex_indices\nend_header\n3 0 1 2\n"),
             Catch::StartsWith("bad.ply:3: the file has faces but no 'vertex' element"));
}

TEST_CASE("PLY: malformed data are InputErrors naming the element, the record and the line or byte",
          "[scene][ply]") {
  // Truncated: ascii anywhere in the faces, binary inside a face record.
  CHECK_THAT(
      error_of(kGood.substr(0, kGood.size() - 4)),
      Catch::StartsWith("bad.ply: truncated: element 'face' 2 of 3 (0-based) is incomplete: list "
                        "'vertex_indices' (line 19) declares 5 items, but only 8 bytes are left"));
  CHECK_THAT(
      error_of(kGood.substr(0, kGood.size() - 13) + "5 3 2          "),
      Catch::StartsWith("bad.ply: truncated: element 'face' 2 of 3 (0-based) is incomplete: the "
                        "file ends (line 19) where item 2 of list 'vertex_indices' was expected"));
  CHECK_THAT(error_of(kGood.substr(0, kGood.size() - 13)),
             Catch::StartsWith("bad.ply: truncated: element 'face' 2 of 3 (0-based) is missing: "
                               "the file ends at line 19"));
  CHECK_THAT(error_of(kGoodBinary.substr(0, kGoodBinary.size() - 3)),
             Catch::Matches("bad\\.ply: truncated: element 'face' 2 of 3 \\(0-based\\) is "
                            "incomplete: the record starts at byte offset [0-9]+ .*"));
  // Inside the vertices: caught before any record is read, from the sizes alone.
  CHECK_THAT(error_of(kGoodBinary.substr(0, kGoodBinary.size() - 40)),
             Catch::StartsWith("bad.ply: truncated: element 'face' ") &&
                 Catch::Contains(" cannot be in the file"));
  CHECK_THAT(error_of(kGood.substr(0, 160)), Catch::StartsWith("bad.ply: truncated: element ") &&
                                                 Catch::Contains(" cannot be in the file"));

  // Counts larger than the file: an error, never an allocation of them.
  for (const char* count : {"4000000000", "18446744073709551615", "100000"}) {
    CAPTURE(count);
    const std::string huge =
        replaced(kGoodBinary, "element face 3", std::string("element face ") + count);
    CHECK_THAT(error_of(huge),
               Catch::StartsWith("bad.ply: truncated: element 'face' ") &&
                   Catch::Contains(" cannot be in the file: the header (line 7) declares"));
    CHECK_THAT(
        error_of(replaced(kGood, "element vertex 7", std::string("element vertex ") + count)),
        Catch::StartsWith("bad.ply: truncated: element 'vertex' ") && Catch::Contains("(line 3)"));
  }
  // A list count of 4e9 in one binary face record.
  Elem f{"face", {{"int", "vertex_indices", "uint"}}, {{{0, 1, 2}}}};
  std::string list = ply({vertices(kXyz), f}, Format::kLittle);
  list.replace(list.size() - 16, 4, std::string("\x00\x28\x6b\xee", 4));
  CHECK_THAT(error_of(list),
             Catch::Contains("truncated: element 'face' 0 of 1 (0-based) is incomplete") &&
                 Catch::Contains("declares 4000000000 items"));
  // The same in ascii.
  CHECK_THAT(error_of(replaced(kGood, "5 3 2 4 6 5", "4000000000 3 2 4 6 5")),
             Catch::StartsWith("bad.ply:") &&
                 Catch::Contains(
                     "element 'face' record 2 (0-based) of 3: expected an integer of type uchar"));
  Elem f32{"face", {{"int", "vertex_indices", "uint"}}, {{{0, 1, 2}}}};
  CHECK_THAT(
      error_of(replaced(ply({vertices(kXyz), f32}, Format::kAscii), "3 0 1 2", "4000000000 0 1 2")),
      Catch::Contains("truncated: element 'face' 0 of 1 (0-based) is incomplete: list "
                      "'vertex_indices' (line 17) declares 4000000000 items"));

  // Indices out of range and negative, in each format.
  for (Format fmt : kFormats) {
    CAPTURE(format_line(fmt));
    Elem out = faces();
    out.records[1][0][2] = 7;
    const std::string where =
        fmt == Format::kAscii ? "bad.ply:18: element 'face' record 1 (0-based) of 3: "
                              : "bad.ply: element 'face' record 1 (0-based) of 3 at byte offset ";
    CHECK_THAT(error_of(ply({vertices(kXyz), out}, fmt)),
               Catch::StartsWith(where) &&
                   Catch::Contains("item 2 of list 'vertex_indices': vertex index 7 is out of "
                                   "range (the file has 7 vertices: 0 to 6)"));
    Elem negative = faces();
    negative.records[2][0][4] = -1;
    CHECK_THAT(error_of(ply({vertices(kXyz), negative}, fmt)),
               Catch::StartsWith("bad.ply:") &&
                   Catch::Contains("element 'face' record 2 (0-based) of 3") &&
                   Catch::Contains("item 4 of list 'vertex_indices': vertex index -1 is negative"));
    Elem two = faces();
    two.records[0][0] = {0, 1};
    CHECK_THAT(error_of(ply({vertices(kXyz), two}, fmt)),
               Catch::StartsWith(fmt == Format::kAscii ? "bad.ply:17: " : "bad.ply: ") &&
                   Catch::Contains("element 'face' record 0 (0-based) of 3") &&
                   Catch::Contains("a face needs at least 3 vertex indices, this one has 2"));
    Elem no_faces = faces();
    no_faces.records.clear();
    CHECK_THAT(error_of(ply({vertices(kXyz), no_faces}, fmt)),
               Catch::StartsWith("bad.ply: contains no triangles"));
    CHECK_THAT(error_of(ply({vertices(kXyz)}, fmt)),
               Catch::StartsWith("bad.ply: contains no triangles"));
  }
  // A uint index beyond int range, and an unsigned char "negative" that is 255.
  Elem big_index{"face", {{"uint", "vertex_indices", "uchar"}}, {{{0, 1, 4294967295.0}}}};
  CHECK_THAT(error_of(ply({vertices(kXyz), big_index}, Format::kBig)),
             Catch::Contains("vertex index 4294967295 is out of range"));

  // ascii values: not numbers, not of their type, too many or too few on a line, trailing data.
  CHECK_THAT(error_of(replaced(kGood, "0.5 1.5 0.25", "0.5 abc 0.25")),
             Catch::StartsWith("bad.ply:14: element 'vertex' record 4 (0-based) of 7: expected a "
                               "number of type float for property 'y', found 'abc'"));
  CHECK_THAT(error_of(replaced(kGood, "0.5 1.5 0.25", "0.5 1.5x 0.25")),
             Catch::Contains("found '1.5x'"));
  CHECK_THAT(
      error_of(replaced(kGood, "3 0 1 5", "3 0 1.0 5")),
      Catch::StartsWith(
          "bad.ply:17: element 'face' record 0 (0-based) of 3: expected an integer of type int"));
  CHECK_THAT(error_of(replaced(kGood, "3 0 1 5", "-3 0 1 5")),
             Catch::Contains("expected an integer of type uchar (0 to 255) for the count of list "
                             "'vertex_indices', found '-3'"));
  CHECK_THAT(error_of(replaced(kGood, "0.5 1.5 0.25", "0.5 1.5 0.25 9")),
             Catch::StartsWith("bad.ply:14: element 'vertex' record 4 (0-based) of 7: more values "
                               "than its 3 properties declare"));
  CHECK_THAT(error_of(replaced(kGood, "0.5 1.5 0.25", "0.5 1.5\n0.25")),
             Catch::StartsWith("bad.ply:14: element 'vertex' record 4 (0-based) of 7: the line "
                               "ends where property 'z' was expected"));
  CHECK_THAT(error_of(kGood + "1 2 3\n"),
             Catch::StartsWith("bad.ply:20: unexpected data after the last element: '1'"));
  CHECK(read(kGood + "\n \n").triangles == kTriangles);  // white space after the data is fine
  CHECK_THAT(error_of(kGoodBinary + "xy"),
             Catch::StartsWith(
                 "bad.ply: 2 bytes of unexpected data after the last element, from byte offset " +
                 std::to_string(kGoodBinary.size())));
  // A header that says binary over ascii data: records of the wrong size.
  CHECK_THAT(error_of(replaced(kGood, "format ascii", "format binary_little_endian")),
             Catch::StartsWith("bad.ply: "));
}

TEST_CASE(
    "PLY: every prefix and many corruptions of valid files are InputErrors or meshes, never "
    "crashes",
    "[scene][ply]") {
  // (No normals: a corrupted one would be repaired with a warning per case.)
  Elem v = vertices({"x", "y", "z", "u", "v"});
  v.props.push_back({"float", "weights", "uchar"});
  for (auto& r : v.records) r.push_back({1, 2});
  for (Format fmt : kFormats) {
    CAPTURE(format_line(fmt));
    const std::string good = ply({v, faces("uchar", "int")}, fmt);
    REQUIRE(read(good).triangles == kTriangles);
    for (size_t n = 0; n < good.size(); ++n) {
      CAPTURE(n);
      try {
        read(good.substr(0, n));
        // Only ascii's last white space can go: "... 6 5 \n".
        CHECK((fmt == Format::kAscii && n + 2 >= good.size()));
      } catch (const zrak::InputError& e) {
        CHECK_THAT(e.what(), Catch::StartsWith("test.ply:"));
      }
    }
    // Every byte set to a few values: either a mesh or an InputError, nothing else.
    uint64_t meshes = 0, errors = 0;
    for (size_t i = 0; i < good.size(); ++i)
      for (unsigned char b : {0x00, 0x01, 0x20, 0x2d, 0x39, 0x7f, 0x80, 0xff}) {
        std::string bad = good;
        bad[i] = static_cast<char>(b);
        try {
          read(bad);
          ++meshes;
        } catch (const zrak::InputError&) {
          ++errors;
        }
      }
    CHECK(errors > 0);
    CHECK(meshes > 0);
  }
}

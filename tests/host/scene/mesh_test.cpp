// Mesh loading (Assimp formats and .tri), validation, and the image files beside them.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "host/core/check.h"
#include "host/scene/mesh.h"
#include "tests/support/input_error.h"
#include "tests/support/temp_dir.h"

namespace fs = std::filesystem;
using zrak::Mesh;
using zrak::Vec3;
using zrak::test::input_error;
using zrak::test::TempDir;

namespace {

const std::string kData = ZRAK_TEST_DATA_DIR;
const std::string kEdge = kData + "/obj-edgecases/";

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// .tri bytes as the format defines them; the tests run on little-endian hosts only, which
// the check below makes explicit rather than silently writing the wrong order.
void write_floats(const std::string& path, const std::vector<float>& values) {
  const uint32_t one = 1;
  REQUIRE(*reinterpret_cast<const unsigned char*>(&one) == 1);
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(values.data()),
            static_cast<std::streamsize>(values.size() * sizeof(float)));
}


void check_normals_usable(const Mesh& m) {
  REQUIRE(m.normals.size() == m.positions.size());
  size_t bad = 0;
  for (const Vec3& n : m.normals)
    if (!zrak::is_finite(n) || std::abs(glm::length(n) - 1.0f) > 1e-3f) ++bad;
  CHECK(bad == 0);
}

void check_bounds(const zrak::Bounds3& b, const Vec3& min, const Vec3& max) {
  for (int a = 0; a < 3; ++a) {
    CHECK(b.min[a] == Approx(min[a]).margin(1e-5));
    CHECK(b.max[a] == Approx(max[a]).margin(1e-5));
  }
}


}  // namespace

// --- Real models ---------------------------------------------------------------------------

TEST_CASE("the Stanford bunny PLY loads with all its triangles", "[scene]") {
  const Mesh m = zrak::load_mesh(std::string(ZRAK_SOURCE_DIR) + "/scenes/bunny/bun_zipper.ply");
  CHECK(m.triangle_count() == 69451);
  CHECK(m.degenerate_count == 0);
  CHECK(m.uvs.empty());
  check_normals_usable(m);  // the PLY has none: generated at load
  // The bunny's well-known extent, in metres, standing on y ≈ 0.033.
  check_bounds(m.bounds(), {-0.0946899f, 0.0329874f, -0.0618736f}, {0.0610091f, 0.187321f, 0.0587997f});
}

TEST_CASE("the Stanford dragon (res2) PLY loads with all its triangles", "[scene]") {
  const Mesh m = zrak::load_mesh(kData + "/dragon/dragon_vrip_res2.ply");
  CHECK(m.triangle_count() == 202520);  // = the PLY header's "element face 202520"
  CHECK(m.degenerate_count == 0);
  check_normals_usable(m);
  check_bounds(m.bounds(), {-0.108188f, 0.0527392f, -0.0503454f}, {0.0964062f, 0.197139f, 0.0411367f});
}

TEST_CASE("the Utah teapot OBJ loads with all its triangles", "[scene]") {
  const Mesh m = zrak::load_mesh(kData + "/teapot/teapot.obj");
  CHECK(m.triangle_count() == 6320);
  CHECK(m.degenerate_count == 0);
  CHECK(m.uvs.empty());
  check_normals_usable(m);  // no vn lines in the file
  check_bounds(m.bounds(), {-3.0f, 0.0f, -2.0f}, {3.434f, 3.15f, 2.0f});
}

// --- .tri ----------------------------------------------------------------------------------

TEST_CASE(".tri round trip keeps every triangle, in order, with id = index", "[scene]") {
  TempDir dir;
  // An indexed mesh with shared vertices: .tri must unshare them, not lose them.
  Mesh src;
  src.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1.5f, 2.25f, 1e-3f}};
  src.triangles = {{0, 1, 2}, {0, 2, 3}, {1, 3, 4}, {4, 3, 2}};
  const std::string path = dir.file("mesh.tri");
  zrak::save_tri(path, src);
  CHECK(fs::file_size(path) == 4 * 36);
  CHECK(dir.entries() == 1);  // no temporary file left behind

  const Mesh m = zrak::load_tri(path);
  CHECK(m.source == path);
  REQUIRE(m.triangle_count() == src.triangle_count());
  CHECK(m.positions.size() == 3 * src.triangle_count());
  CHECK(m.normals.empty());
  CHECK(m.uvs.empty());
  CHECK(m.degenerate_count == 0);
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    CHECK(m.triangles[t] == glm::uvec3(3 * t, 3 * t + 1, 3 * t + 2));
    for (int k = 0; k < 3; ++k) CHECK(m.vertex(t, k) == src.vertex(t, k));
  }

  // Saving again replaces the file whole.
  src.triangles.resize(1);
  zrak::save_tri(path, src);
  CHECK(zrak::load_tri(path).triangle_count() == 1);
  CHECK(dir.entries() == 1);
}

TEST_CASE("load_mesh picks the .tri reader by extension, whatever its case", "[scene]") {
  TempDir dir;
  const std::string path = dir.file("UPPER.TRI");
  write_floats(path, {0, 0, 0, 1, 0, 0, 0, 1, 0});
  const Mesh m = zrak::load_mesh(path);
  CHECK(m.triangle_count() == 1);
  CHECK(m.normals.empty());  // Assimp would have generated normals
}

TEST_CASE("malformed .tri files are InputErrors naming the problem", "[scene]") {
  TempDir dir;

  SECTION("a size that is not a whole number of triangles") {
    const std::string path = dir.file("odd.tri");
    write_text(path, std::string(37, '\0'));
    const std::string msg = input_error([&] { zrak::load_tri(path); });
    CHECK_THAT(msg, Catch::Contains(path));
    CHECK_THAT(msg, Catch::Contains("size 37 bytes is not a multiple of 36"));
  }
  SECTION("an empty file") {
    const std::string path = dir.file("empty.tri");
    write_text(path, "");
    CHECK_THAT(input_error([&] { zrak::load_tri(path); }), Catch::Contains("contains no triangles"));
  }
  SECTION("a NaN names the triangle and vertex") {
    const std::string path = dir.file("nan.tri");
    const float nan = std::numeric_limits<float>::quiet_NaN();
    write_floats(path, {0, 0, 0, 1, 0, 0, 0, 1, 0,  //
                        0, 0, 1, 1, 0, 1, 0, nan, 1,  // triangle 1, vertex 2
                        0, 0, 2, 1, 0, 2, 0, 1, 2});
    const std::string msg = input_error([&] { zrak::load_tri(path); });
    CHECK_THAT(msg, Catch::Contains(path));
    CHECK_THAT(msg, Catch::Contains("triangle 1 vertex 2 has a non-finite coordinate"));
  }
  SECTION("an infinity is rejected too") {
    const std::string path = dir.file("inf.tri");
    const float inf = std::numeric_limits<float>::infinity();
    write_floats(path, {-inf, 0, 0, 1, 0, 0, 0, 1, 0});
    CHECK_THAT(input_error([&] { zrak::load_tri(path); }), Catch::Contains("triangle 0 vertex 0"));
  }
}

TEST_CASE("degenerate triangles are counted and keep their ids", "[scene]") {
  TempDir dir;
  const std::string path = dir.file("degenerate.tri");
  write_floats(path, {0, 0, 0, 1, 0, 0, 0, 1, 0,   // 0: fine
                      2, 2, 2, 2, 2, 2, 3, 0, 0,   // 1: two coincident vertices
                      0, 0, 1, 1, 0, 1, 0, 1, 1,   // 2: fine
                      0, 0, 0, 1, 1, 1, 2, 2, 2,   // 3: collinear
                      5, 5, 5, 6, 5, 5, 5, 5, 6});  // 4: fine
  const Mesh m = zrak::load_tri(path);
  CHECK(m.triangle_count() == 5);
  CHECK(m.degenerate_count == 2);
  CHECK(m.vertex(3, 1) == Vec3(1, 1, 1));
}

TEST_CASE("is_degenerate is relative to the triangle's size", "[scene]") {
  // Tiny but well shaped: not degenerate (a fixed area threshold would say it is).
  CHECK_FALSE(zrak::is_degenerate({0, 0, 0}, {1e-20f, 0, 0}, {0, 1e-20f, 0}));
  // Far from the origin: float spacing there is ~1e-3, still a proper triangle.
  CHECK_FALSE(zrak::is_degenerate({14678, 0, 9605}, {14678, 1, 9605}, {14679, 0, 9605}));
  // A sliver at sin(angle) ~ 2e-7 is below the 1e-6 threshold; one at ~2e-5 is not.
  CHECK(zrak::is_degenerate({0, 0, 0}, {1, 0, 0}, {0.5f, 1e-7f, 0}));
  CHECK_FALSE(zrak::is_degenerate({0, 0, 0}, {1, 0, 0}, {0.5f, 1e-5f, 0}));
  CHECK(zrak::is_degenerate({1, 2, 3}, {1, 2, 3}, {1, 2, 3}));
}

// --- validate_mesh on meshes built in code ------------------------------------------------

TEST_CASE("validate_mesh rejects bad indices, positions and texture coordinates", "[scene]") {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}};

  SECTION("an index past the last vertex") {
    m.triangles.push_back({0, 1, 5});
    const std::string msg = input_error([&] { zrak::validate_mesh(m); });
    CHECK_THAT(msg, Catch::StartsWith("<mesh>: "));  // no file: still a name
    CHECK_THAT(msg, Catch::Contains("triangle 1 uses vertex 5 but there are only 3 vertices"));
  }
  SECTION("a non-finite position") {
    m.source = "model.obj";
    m.positions[2].z = std::numeric_limits<float>::infinity();
    CHECK_THAT(input_error([&] { zrak::validate_mesh(m); }),
               Catch::StartsWith("model.obj: vertex 2 (0-based) has a non-finite coordinate"));
  }
  SECTION("a non-finite texture coordinate") {
    m.uvs = {{0, 0}, {std::nanf(""), 0}, {0, 1}};
    CHECK_THAT(input_error([&] { zrak::validate_mesh(m); }),
               Catch::Contains("vertex 1 (0-based) has a non-finite texture coordinate"));
  }
  SECTION("a normal per vertex or none") {
    m.normals = {{0, 0, 1}};
    CHECK_THAT(input_error([&] { zrak::validate_mesh(m); }), Catch::Contains("1 normals for 3 vertices"));
  }
}

TEST_CASE("validate_mesh recomputes normals that cannot be normalised", "[scene]") {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}};
  m.triangles = {{0, 1, 2}, {3, 3, 3}};  // vertex 3 only in a degenerate triangle
  const float nan = std::numeric_limits<float>::quiet_NaN();
  m.normals = {{nan, nan, nan}, {0, 0, 0}, {0, 0.6f, 0.8f}, {0, 0, 0}};
  zrak::validate_mesh(m);
  CHECK(m.normals[0] == Vec3(0, 0, 1));  // the triangle's own normal
  CHECK(m.normals[1] == Vec3(0, 0, 1));
  CHECK(m.normals[2] == Vec3(0, 0.6f, 0.8f));  // a good normal is left alone
  check_normals_usable(m);  // vertex 3 gets an arbitrary unit normal: it is never hit
  CHECK(m.degenerate_count == 1);
}

// --- Odd and malformed OBJ files -----------------------------------------------------------

// What Assimp 5.2 (with zrak's post-processing) makes of each file, found by running it.
// Every file either loads with the given counts or is an InputError containing `error`.
struct ObjCase {
  const char* file;
  const char* error;  // nullptr: loads
  size_t triangles;
  size_t degenerate;
};

const ObjCase kObjCases[] = {
    {"cube.obj", nullptr, 12, 0},  // 6 quads in 6 groups, 3 materials
    // "v nan -nan nan" and "v inf -inf inf" reach Assimp's positions as NaN/inf
    // ("1.#IND"-style spellings parse as finite numbers); the first face uses them.
    {"test-nan.obj", "vertex 0 (0-based) has a non-finite coordinate (nan, nan, nan)", 0, 0},
    {"invalid-face-definition.obj", "contains no triangles", 0, 0},  // "f 1" and "f 8 7" only
    // 10 bytes ("f -4 -3 -2"): Assimp refuses any OBJ under 16 bytes before parsing it.
    {"invalid-relative-vertex-index.obj", "cannot load: OBJ-file is too small", 0, 0},
    {"invalid-relative-texture-index.obj", "cannot load: OBJ: vertex index out of range", 0, 0},
    {"issue-140-zero-face-idx.obj", "cannot load: OBJ: Invalid face index", 0, 0},  // 1-based
    {"line-prim.obj", "contains no triangles", 0, 0},
    {"points-prim.obj", "contains no triangles", 0, 0},
    {"issue-295-trianguation-failure.obj", nullptr, 28, 0},  // 14 quads far from the origin
    {"issue-319-002.obj", nullptr, 14, 1},  // 7-, 8- and 5-gons; two vertices coincide
    // A 10-gon with collinear runs: half its fan is zero-area, and Assimp's smooth normals
    // at those vertices come out unusable (repaired).
    {"issue-319-003.obj", nullptr, 8, 4},
    {"issue-330.obj", nullptr, 3, 0},
    {"issue-161-inconsistent-f.obj", nullptr, 12, 0},  // "f 5 1 3" among "f a/b" faces
    // "v x y z w": Assimp divides by w (tinyobjloader ignores it), so the cube is 20 units tall.
    {"cube-vertex-w-component.obj", nullptr, 12, 0},
    // A valid file, but Assimp's OBJ parser misreads ".8e-1" (no leading digit).
    {"leading-decimal-dot-issue-201.obj", "cannot load: OBJ: vertex index out of range", 0, 0},
    // The geometry is fine; Assimp fails the whole load on the MTL's "aniso 0.7" line.
    {"pbr-mat-ext.obj", "cannot load: Cannot parse string \"niso\" as a real number", 0, 0},
    {"issue-356-leading-spaces-newmtl.obj", "contains no triangles", 0, 0},  // materials only
    {"missing_material_file.obj", nullptr, 36, 0},  // its mtllib is commented out
    {"smoothing-group-two-squares.obj", nullptr, 3, 0},  // "f 1//1" with every vn commented out
    {"skin-weight.obj", nullptr, 12, 0},  // "vw" lines are ignored
};

TEST_CASE("odd and malformed OBJ files load or are InputErrors, never crashes", "[scene]") {
  for (const ObjCase& c : kObjCases) {
    const std::string path = kEdge + c.file;
    INFO(path);
    if (c.error != nullptr) {
      const std::string msg = input_error([&] { zrak::load_mesh(path); });
      CHECK_THAT(msg, Catch::StartsWith(path + ": "));
      CHECK_THAT(msg, Catch::Contains(c.error));
    } else {
      const Mesh m = zrak::load_mesh(path);
      CHECK(m.triangle_count() == c.triangles);
      CHECK(m.degenerate_count == c.degenerate);
      check_normals_usable(m);
    }
  }
}

TEST_CASE("the w component of OBJ vertices divides the position (Assimp's reading)", "[scene]") {
  const Mesh m = zrak::load_mesh(kEdge + "cube-vertex-w-component.obj");
  // Vertex 4 is "v 2 2 2 0.4": it lands at (5, 5, 5).
  bool found = false;
  for (const Vec3& p : m.positions) found = found || glm::length(p - Vec3(5.0f)) < 1e-5f;
  CHECK(found);
}

TEST_CASE("OBJ files with no geometry are InputErrors", "[scene]") {
  TempDir dir;
  SECTION("an empty file") {
    const std::string path = dir.file("empty.obj");
    write_text(path, "");
    CHECK_THAT(input_error([&] { zrak::load_mesh(path); }), Catch::Contains("contains no triangles"));
  }
  SECTION("only comments") {
    const std::string path = dir.file("comments.obj");
    write_text(path, "# nothing here\n# nor here\n");
    CHECK_THAT(input_error([&] { zrak::load_mesh(path); }), Catch::Contains("contains no triangles"));
  }
}

TEST_CASE("a missing or unreadable file is an InputError naming it", "[scene]") {
  TempDir dir;
  for (const char* name : {"missing.obj", "missing.ply", "missing.tri"}) {
    const std::string path = dir.file(name);
    const std::string msg = input_error([&] { zrak::load_mesh(path); });
    CHECK_THAT(msg, Catch::StartsWith(path + ": "));
    CHECK_THAT(msg, Catch::Contains("cannot open file"));
  }
  const std::string msg = input_error([&] { zrak::load_mesh(dir.file("")); });  // a directory
  CHECK_THAT(msg, Catch::Contains("cannot open file"));
}

TEST_CASE("UVs are kept, and filled with 0 for parts that have none", "[scene]") {
  TempDir dir;
  const std::string path = dir.file("mixed.obj");
  write_text(path,
             "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0.5 0.25\nf 1/1 2/1 3/1\n"
             "o plain\nv 0 0 1\nv 1 0 1\nv 0 1 1\nf 4 5 6\n");
  const Mesh m = zrak::load_mesh(path);
  REQUIRE(m.triangle_count() == 2);
  REQUIRE(m.uvs.size() == m.positions.size());
  // Assimp may reorder the parts; count triangles by their UVs instead.
  int textured = 0, filled = 0;
  for (const glm::uvec3& t : m.triangles) {
    const auto uv = m.uvs[t[0]];
    CHECK(m.uvs[t[1]] == uv);
    CHECK(m.uvs[t[2]] == uv);
    if (uv == zrak::Vec2(0.5f, 0.25f)) ++textured;
    if (uv == zrak::Vec2(0.0f)) ++filled;
  }
  CHECK(textured == 1);
  CHECK(filled == 1);
}

TEST_CASE("NaN normals in an OBJ are recomputed, not passed on", "[scene]") {
  TempDir dir;
  const std::string path = dir.file("nan-normals.obj");
  write_text(path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn nan nan nan\nvn 0 0 1\nvn 0 0 0\nf 1//1 2//2 3//3\n");
  const Mesh m = zrak::load_mesh(path);
  check_normals_usable(m);
  for (const Vec3& n : m.normals) CHECK(n == Vec3(0, 0, 1));
}

// --- image_io --------------------------------------------------------------------------------

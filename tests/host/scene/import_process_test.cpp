// The model importer process (host/scene/import_process.h): Assimp's crashes, aborts, hangs
// and memory blow-ups are one InputError naming the file, the next file imports, and the
// scene that comes back through assbin is the one Assimp gives in-process.
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "host/anim/character_import.h"
#include "host/core/check.h"
#include "host/scene/mesh.h"
#include "host/scene/model.h"
#include "host/scene/scene.h"
#include "tests/support/gltf_quad.h"
#include "tests/support/input_error.h"
#include "tests/support/temp_dir.h"

namespace fs = std::filesystem;
using zrak::test::input_error;
using zrak::test::TempDir;

namespace {

const std::string kData = ZRAK_TEST_DATA_DIR;
const std::string kSource = ZRAK_SOURCE_DIR;

// Sets (or, with nullptr, unsets) an environment variable for a scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value)
      ::setenv(name, value, 1);
    else
      ::unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_)
      ::setenv(name_.c_str(), old_->c_str(), 1);
    else
      ::unsetenv(name_.c_str());
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  std::string name_;
  std::optional<std::string> old_;
};

std::string write_triangle(const TempDir& dir) {
  const std::string path = dir.file("triangle.obj");
  std::ofstream(path) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  return path;
}

std::string crashed(const std::string& path, const std::string& signal) {
  return path + ": the model importer crashed (" + signal + "): the file is malformed or not supported";
}

// Ends whatever importer process runs now, so that the next import starts one afresh (with
// the environment as it is then).
void restart_importer(const std::string& good_file) {
  ScopedEnv fault("ZRAK_IMPORTER_TEST_FAULT", "segv");
  CHECK(input_error([&] { zrak::load_mesh(good_file); }) == crashed(good_file, "SIGSEGV"));
}

void check_same_mesh(const zrak::Mesh& a, const zrak::Mesh& b) {
  CHECK(a.positions == b.positions);
  CHECK(a.normals == b.normals);
  CHECK(a.uvs == b.uvs);
  CHECK(a.tangents == b.tangents);
  CHECK(a.triangles == b.triangles);
  CHECK(a.degenerate_count == b.degenerate_count);
}

}  // namespace

TEST_CASE("Importer process: a crash or an abort is one InputError naming the file, and the next file imports",
          "[scene][importer]") {
  ScopedEnv child("ZRAK_IMPORT_IN_PROCESS", nullptr);
  TempDir dir;
  const std::string path = write_triangle(dir);
  for (const auto& [fault, signal] : {std::pair{"segv", "SIGSEGV"}, std::pair{"abort", "SIGABRT"}}) {
    INFO(fault);
    {
      ScopedEnv f("ZRAK_IMPORTER_TEST_FAULT", fault);
      CHECK(input_error([&] { zrak::load_mesh(path); }) == crashed(path, signal));
      // Each request while it is set: the fresh process fails the same way.
      CHECK(input_error([&] { zrak::load_mesh(path); }) == crashed(path, signal));
    }
    CHECK(zrak::load_mesh(path).triangle_count() == 1);
    CHECK(zrak::load_mesh(path).triangle_count() == 1);  // the same process again
  }
}

TEST_CASE("Importer process: past ZRAK_IMPORT_TIMEOUT_S it is stopped, and the next file imports",
          "[scene][importer]") {
  ScopedEnv child("ZRAK_IMPORT_IN_PROCESS", nullptr);
  TempDir dir;
  const std::string path = write_triangle(dir);
  {
    ScopedEnv timeout("ZRAK_IMPORT_TIMEOUT_S", "0.5");
    ScopedEnv fault("ZRAK_IMPORTER_TEST_FAULT", "hang");
    const auto start = std::chrono::steady_clock::now();
    CHECK(input_error([&] { zrak::load_mesh(path); }) ==
          path + ": the model importer took longer than 0.5 s: the file is malformed or too large "
                 "(ZRAK_IMPORT_TIMEOUT_S raises the limit)");
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    CHECK(seconds >= 0.5);
    CHECK(seconds < 20.0);
  }
  CHECK(zrak::load_mesh(path).triangle_count() == 1);
  ScopedEnv timeout("ZRAK_IMPORT_TIMEOUT_S", "soon");
  CHECK_THROWS_WITH(zrak::load_mesh(path), "ZRAK_IMPORT_TIMEOUT_S='soon': expected a number of seconds above 0");
}

TEST_CASE("Importer process: past ZRAK_IMPORT_MEMORY_MB it is stopped, and the next file imports",
          "[scene][importer]") {
  ScopedEnv child("ZRAK_IMPORT_IN_PROCESS", nullptr);
  TempDir dir;
  const std::string path = write_triangle(dir);
  ScopedEnv memory("ZRAK_IMPORT_MEMORY_MB", "1024");
  restart_importer(path);  // the limit applies from the next process on
  {
    ScopedEnv fault("ZRAK_IMPORTER_TEST_FAULT", "oom");
    CHECK(input_error([&] { zrak::load_mesh(path); }) ==
          path + ": the model importer needed more than 1024 MiB: the file is malformed or too large "
                 "(ZRAK_IMPORT_MEMORY_MB raises the limit)");
  }
  CHECK(zrak::load_mesh(path).triangle_count() == 1);
}

TEST_CASE("Importer process: ZRAK_IMPORTER names the program, and one that fails says how", "[scene][importer]") {
  ScopedEnv child("ZRAK_IMPORT_IN_PROCESS", nullptr);
  TempDir dir;
  const std::string path = write_triangle(dir);
  const std::string fake = dir.file("fake-importer");
  // Reads the request's header, so that it surely got one, and gives up.
  std::ofstream(fake) << "#!/bin/sh\necho 'fake importer: no Assimp here' >&2\nhead -c 16 <&3 >/dev/null\nexit 3\n";
  fs::permissions(fake, fs::perms::owner_all);
  restart_importer(path);
  {
    ScopedEnv importer("ZRAK_IMPORTER", fake.c_str());
    CHECK(input_error([&] { zrak::load_mesh(path); }) ==
          path + ": the model importer exited with status 3 before it answered: fake importer: no Assimp here");
  }
  CHECK(zrak::load_mesh(path).triangle_count() == 1);  // the real one again
}

TEST_CASE("Importer process: meshes, materials and character parts are those of an in-process import",
          "[scene][importer]") {
  ScopedEnv child("ZRAK_IMPORT_IN_PROCESS", nullptr);
  const std::vector<std::string> files = {
      kData + "/cornell-box/cornell_box.obj",   kData + "/teapot/teapot.obj",
      kData + "/3ds/cube_with_diffuse_texture.3DS", kData + "/3ds/fels.3ds",
      kData + "/gltf-box-animated/BoxAnimated.glb", kData + "/gltf-Fox/Fox.glb",
  };
  for (const std::string& file : files) {
    INFO(file);
    zrak::Mesh child_mesh = zrak::load_mesh(file);
    zrak::Scene child_scene;
    const zrak::MeshObject child_model = zrak::load_model(file, child_scene);
    ScopedEnv in_process("ZRAK_IMPORT_IN_PROCESS", "1");
    check_same_mesh(child_mesh, zrak::load_mesh(file));
    zrak::Scene scene;
    const zrak::MeshObject model = zrak::load_model(file, scene);
    check_same_mesh(child_model.mesh, model.mesh);
    CHECK(child_model.triangle_material == model.triangle_material);
    REQUIRE(child_scene.materials.size() == scene.materials.size());
    for (size_t m = 0; m < scene.materials.size(); ++m) {
      CHECK(child_scene.materials[m].name == scene.materials[m].name);
      CHECK(child_scene.materials[m].color.constant == scene.materials[m].color.constant);
      CHECK(child_scene.materials[m].color.texture == scene.materials[m].color.texture);
    }
    REQUIRE(child_scene.textures.size() == scene.textures.size());
    for (size_t t = 0; t < scene.textures.size(); ++t) {
      CHECK(child_scene.textures[t].path == scene.textures[t].path);
      CHECK(child_scene.textures[t].texels == scene.textures[t].texels);
    }
  }
  // Characters: part names come from aiMesh::mName, which assbin drops (import_wire.h's extras).
  for (const std::string& file : {kSource + "/scenes/characters/robot-expressive/RobotExpressive.glb",
                                  kSource + "/scenes/characters/dwarf/dwarf1.ms3d", kData + "/gltf-Fox/Fox.glb"}) {
    INFO(file);
    zrak::Scene child_scene, scene;
    zrak::CharacterParts child_parts, parts;
    const zrak::Character child_character = zrak::load_character(file, child_scene, &child_parts);
    ScopedEnv in_process("ZRAK_IMPORT_IN_PROCESS", "1");
    const zrak::Character character = zrak::load_character(file, scene, &parts);
    REQUIRE(child_parts.parts.size() == parts.parts.size());
    CHECK(child_parts.part_node == parts.part_node);
    for (size_t p = 0; p < parts.parts.size(); ++p) {
      CHECK(child_parts.parts[p].name == parts.parts[p].name);
      REQUIRE(child_parts.parts[p].meshes.size() == parts.parts[p].meshes.size());
      for (size_t m = 0; m < parts.parts[p].meshes.size(); ++m) {
        CHECK(child_parts.parts[p].meshes[m].name == parts.parts[p].meshes[m].name);
        check_same_mesh(child_parts.parts[p].meshes[m].mesh, parts.parts[p].meshes[m].mesh);
      }
    }
    REQUIRE(child_character.clips.size() == character.clips.size());
    for (size_t c = 0; c < character.clips.size(); ++c) CHECK(child_character.clips[c].name == character.clips[c].name);
  }
}

TEST_CASE("Importer process: a glTF file's tangents and their handedness come through as in-process", "[scene][importer]") {
  ScopedEnv child("ZRAK_IMPORT_IN_PROCESS", nullptr);
  TempDir dir;
  const std::string path = zrak::test::write_gltf_quad(dir.path().string(), "q", {{"name", "plain"}}, {}, true, {}, -1.0f);
  const zrak::Mesh child_mesh = zrak::load_mesh(path);
  REQUIRE(child_mesh.tangents.size() == child_mesh.positions.size());
  for (const zrak::Vec4& t : child_mesh.tangents) CHECK(t == zrak::Vec4(1, 0, 0, -1));
  ScopedEnv in_process("ZRAK_IMPORT_IN_PROCESS", "1");
  check_same_mesh(child_mesh, zrak::load_mesh(path));
}

TEST_CASE("Importer process: several threads import at once", "[scene][importer]") {
  ScopedEnv child("ZRAK_IMPORT_IN_PROCESS", nullptr);
  const std::vector<std::string> files = {kData + "/cornell-box/cornell_box.obj", kData + "/teapot/teapot.obj",
                                          kData + "/3ds/fels.3ds", kData + "/gltf-Fox/Fox.glb"};
  std::vector<size_t> expected;
  for (const std::string& file : files) expected.push_back(zrak::load_mesh(file).triangle_count());
  std::vector<size_t> got(files.size() * 4, 0);
  std::vector<std::string> errors(got.size());
  std::vector<std::thread> threads;
  for (size_t i = 0; i < got.size(); ++i)
    threads.emplace_back([&, i] {
      try {
        got[i] = zrak::load_mesh(files[i % files.size()]).triangle_count();
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
    });
  for (std::thread& t : threads) t.join();
  for (size_t i = 0; i < got.size(); ++i) {
    INFO(files[i % files.size()] << ": " << errors[i]);
    CHECK(errors[i].empty());
    CHECK(got[i] == expected[i % files.size()]);
  }
}

TEST_CASE("Importer process: a face of one or two vertices beside triangles passes validation", "[scene][importer]") {
  // Assimp's OBJ importer files such faces as polygons, which validation refuses
  // (import_wire.h's read_scene corrects the flags for it).
  TempDir dir;
  const std::string path = dir.file("mixed.obj");
  std::ofstream(path) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 4\nf 3 4\nf 2 4 3\n";
  for (const char* in_process : {"0", "1"}) {
    INFO("ZRAK_IMPORT_IN_PROCESS=" << in_process);
    ScopedEnv mode("ZRAK_IMPORT_IN_PROCESS", in_process);
    CHECK(zrak::load_mesh(path).triangle_count() == 2);
  }
}

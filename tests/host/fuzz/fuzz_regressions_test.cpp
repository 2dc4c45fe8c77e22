// Every input a fuzz target once failed on (tests/fuzz/README.md), fed again to the same entry
// point: tests/data/fuzz-regressions/<target>/<file>. Each must load or give a zrak::Error (an
// InputError naming the file), never crash, hang or throw anything else. Run under ASan and
// UBSan by `make test-sanitize`, which is what catches a quiet out-of-bounds read again.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "host/anim/character_import.h"
#include "host/anim/gltf_channels.h"
#include "host/animated/aff.h"
#include "host/core/check.h"
#include "host/core/file_io.h"
#include "host/core/image_io.h"
#include "host/scene/obj_convention.h"
#include "host/scene/ply_reader.h"
#include "host/scene/scene_json.h"
#include "host/scene/texture.h"
#include "tests/support/temp_dir.h"

namespace fs = std::filesystem;

namespace {

void write(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}
void write(const std::string& path, const std::string& text) { write(path, std::vector<char>(text.begin(), text.end())); }

std::string tiny_ppm() {
  std::string s = "P6\n2 2\n255\n";
  const unsigned char px[12] = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255};
  s.append(reinterpret_cast<const char*>(px), sizeof px);
  return s;
}

// What each fuzz target does with its bytes (tests/fuzz/fuzz_<target>.cpp), in `dir`.
using Entry = std::function<void(const zrak::test::TempDir& dir, const std::vector<char>& bytes)>;

const std::map<std::string, Entry>& entries() {
  static const std::map<std::string, Entry> map{
      {"scene_json",
       [](const zrak::test::TempDir& dir, const std::vector<char>& bytes) {
         write(dir.file("tri.obj"), std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n"));
         write(dir.file("tex.ppm"), tiny_ppm());
         write(dir.file("scene.json"), bytes);
         zrak::load_scene_json_full(dir.file("scene.json"));
       }},
      {"aff",
       [](const zrak::test::TempDir& dir, const std::vector<char>& bytes) {
         write(dir.file("tex.ppm"), tiny_ppm());
         write(dir.file("inc.aff"), std::string("p 3\n0 0 0\n1 0 0\n0 1 0\n"));
         write(dir.file("scene.aff"), bytes);
         zrak::AffScene aff = zrak::load_aff(dir.file("scene.aff"));
         for (int f : {0, aff.frame_count / 2, aff.frame_count - 1}) aff.apply(aff.frame_time(f), aff.scene);
       }},
      {"ply",
       [](const zrak::test::TempDir&, const std::vector<char>& bytes) {
         zrak::read_ply_memory("fuzz.ply", bytes.data(), bytes.size());
       }},
      {"obj_convention",
       [](const zrak::test::TempDir& dir, const std::vector<char>& bytes) {
         write(dir.file("scene.obj"), bytes);
         if (zrak::uses_obj_convention(dir.file("scene.obj"))) zrak::load_obj_convention(dir.file("scene.obj"));
       }},
      {"ms3d",
       [](const zrak::test::TempDir& dir, const std::vector<char>& bytes) {
         write(dir.file("fuzz.ms3d"), bytes);
         zrak::Scene scene;
         zrak::CharacterParts parts;
         zrak::Character c = zrak::load_character(dir.file("fuzz.ms3d"), scene, &parts);
         for (double t : {0.0, 0.5, 1e3}) c.pose(t);
       }},
      {"gltf",
       [](const zrak::test::TempDir& dir, const std::vector<char>& bytes) {
         const bool glb = bytes.size() >= 4 && std::string(bytes.data(), 4) == "glTF";
         const std::string path = dir.file(glb ? "fuzz.glb" : "fuzz.gltf");
         write(path, bytes);
         const zrak::gltf::File file = zrak::gltf::read_file(path);
         const size_t nodes = file.doc.is_object() && file.doc.contains("nodes") && file.doc["nodes"].is_array()
                                  ? file.doc["nodes"].size() : 0;
         std::vector<int> identity(nodes);
         std::iota(identity.begin(), identity.end(), 0);
         for (const zrak::Clip& clip : zrak::gltf::read_clips(file, identity)) {
           std::vector<zrak::LocalTransform> local(nodes);
           for (double t : {0.0, 0.5 * clip.duration, clip.duration}) clip.apply(t, local);
         }
         zrak::Scene scene;
         zrak::CharacterParts parts;
         zrak::Character c = zrak::load_character(path, scene, &parts);
         for (double t : {0.0, 0.5, 1e3}) c.pose(t);
       }},
      {"image",
       [](const zrak::test::TempDir&, const std::vector<char>& bytes) {
         int width = 0, height = 0;
         const std::vector<float> rgb =
             zrak::read_image_from_memory("fuzz.png", bytes.data(), bytes.size(), "png", width, height);
         zrak::make_texture("fuzz.png", width, height, rgb, 3);
       }},
  };
  return map;
}

}  // namespace

TEST_CASE("fuzz regressions: every reproducer gives an InputError or loads", "[fuzz]") {
  const fs::path root = fs::path(ZRAK_TEST_DATA_DIR) / "fuzz-regressions";
  REQUIRE(fs::is_directory(root));
  size_t count = 0;
  for (const auto& target : fs::directory_iterator(root)) {
    if (!target.is_directory()) continue;
    const std::string name = target.path().filename().string();
    const auto entry = entries().find(name);
    INFO("fuzz target " << name);
    REQUIRE(entry != entries().end());
    for (const auto& file : fs::directory_iterator(target.path())) {
      if (!file.is_regular_file() || file.path().extension() == ".md") continue;
      INFO("reproducer " << file.path().string());
      const std::vector<char> bytes = zrak::read_file(file.path().string());
      zrak::test::TempDir dir;
      try {
        entry->second(dir, bytes);
      } catch (const zrak::Error&) {
        // The proper answer to bad input.
      } catch (const std::exception& e) {
        FAIL("threw a " << typeid(e).name() << " that is no zrak::Error: " << e.what());
      }
      ++count;
    }
  }
  CHECK(count > 0);
}

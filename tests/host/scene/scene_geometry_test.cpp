// Baking a scene's mesh objects and spheres into the kd-tree's world-space primitives.
#include <catch2/catch.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include "host/scene/scene_geometry.h"

using namespace zrak;

namespace {

MeshObject unit_triangle(const std::string& name, const glm::mat4& world_from_object, uint32_t material) {
  MeshObject o;
  o.name = name;
  o.mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  o.mesh.normals = {{0, 0, 1}, {0, 0, 1}, glm::normalize(Vec3(1, 0, 1))};
  o.mesh.uvs = {{0, 0}, {1, 0}, {0, 1}};
  o.mesh.triangles = {{0, 1, 2}};
  o.world_from_object = world_from_object;
  o.triangle_material = {material};
  return o;
}

void check_vec(const Vec3& a, const Vec3& b) {
  CHECK(a.x == Approx(b.x).margin(1e-6));
  CHECK(a.y == Approx(b.y).margin(1e-6));
  CHECK(a.z == Approx(b.z).margin(1e-6));
}

}  // namespace

TEST_CASE("scene geometry: objects baked to world space, ids as the kd-tree numbers them", "[scene]") {
  Scene scene;
  scene.materials.push_back(Material{"red"});
  scene.materials.push_back(Material{"glass"});
  // Moved, and scaled non-uniformly (x by 2): normals by the inverse transpose.
  const glm::mat4 moved = glm::translate(glm::mat4(1.0f), Vec3(10, 0, 0));
  const glm::mat4 stretched = glm::scale(glm::mat4(1.0f), Vec3(2, 1, 1));
  scene.meshes.push_back(unit_triangle("a", moved, 1));
  scene.meshes.push_back(unit_triangle("b", stretched, 2));
  scene.spheres.push_back({"ball", "", Vec3(0, 5, 0), 0.5f, 2});

  const SceneGeometry g = bake_scene_geometry(scene);
  REQUIRE(g.mesh.triangle_count() == 2);
  REQUIRE(g.spheres.size() == 1);
  REQUIRE(g.primitive_count() == 3);
  check_vec(g.mesh.vertex(0, 1), {11, 0, 0});
  check_vec(g.mesh.vertex(1, 1), {2, 0, 0});
  // (1, 0, 1)/√2 under scale (2, 1, 1): the inverse transpose gives (1/2, 0, 1), normalised.
  check_vec(g.mesh.normals[g.mesh.triangles[1][2]], glm::normalize(Vec3(0.5f, 0, 1)));
  check_vec(g.mesh.normals[g.mesh.triangles[0][0]], {0, 0, 1});
  CHECK(g.mesh.uvs[g.mesh.triangles[1][1]] == Vec2(1, 0));
  CHECK(g.material == std::vector<uint32_t>{1, 2, 2});
  CHECK(g.object == std::vector<uint32_t>{0, 1, 2});
  CHECK(g.spheres[0].center == Vec3(0, 5, 0));
  CHECK(g.spheres[0].radius == 0.5f);
}

TEST_CASE("scene geometry: a mirror keeps the winding, a singular transform is an error", "[scene]") {
  Scene scene;
  scene.meshes.push_back(unit_triangle("mirrored", glm::scale(glm::mat4(1.0f), Vec3(-1, 1, 1)), 0));
  const SceneGeometry g = bake_scene_geometry(scene);
  // The face normal from the winding agrees with the transformed shading normal (+z).
  const Vec3 face = glm::cross(g.mesh.vertex(0, 1) - g.mesh.vertex(0, 0), g.mesh.vertex(0, 2) - g.mesh.vertex(0, 0));
  CHECK(face.z > 0.0f);
  check_vec(g.mesh.normals[g.mesh.triangles[0][0]], {0, 0, 1});

  Scene flat;
  flat.source = "flat.json";
  flat.meshes.push_back(unit_triangle("squashed", glm::scale(glm::mat4(1.0f), Vec3(1, 1, 0)), 0));
  CHECK_THROWS_WITH(bake_scene_geometry(flat), Catch::Contains("object 'squashed': its transform is singular"));
}

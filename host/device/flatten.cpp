#include "host/device/flatten.h"

#include "host/accel/triangle_wald.h"

namespace zrak {

std::vector<DevTriAccel> flatten_triangles(const Mesh& mesh) {
  std::vector<DevTriAccel> out(mesh.triangle_count());
  for (size_t i = 0; i < out.size(); ++i) out[i] = make_tri_accel(mesh.vertex(i, 0), mesh.vertex(i, 1), mesh.vertex(i, 2));
  return out;
}

std::vector<DevTriAccel> flatten_leaf_triangles(const std::vector<DevTriAccel>& by_id, const KdTree& tree) {
  std::vector<DevTriAccel> out(tree.leaf_triangles.size());
  for (size_t i = 0; i < out.size(); ++i) {
    const zk_u32 id = tree.leaf_triangles[i];
    out[i] = by_id.at(id);
    out[i].b.w = ZK_AS_FLOAT(id);
  }
  return out;
}

DevKdInfo flatten_kd_info(const KdTree& tree) {
  DevKdInfo info{};
  info.bounds_min = {tree.bounds.min.x, tree.bounds.min.y, tree.bounds.min.z, 0.0f};
  info.bounds_max = {tree.bounds.max.x, tree.bounds.max.y, tree.bounds.max.z, 0.0f};
  return info;
}

}  // namespace zrak

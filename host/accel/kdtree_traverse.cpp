// CPU reference traversal: the algorithm of kernels/lib/kdtree_traverse.cl in C++, used
// by the tests to check the device and the tree.
#include <cmath>

#include "host/accel/kdtree.h"
#include "host/accel/primitive.h"

namespace zrak {
namespace {

// Clips [tmin, tmax] to the slab intersection with `b`; false when the ray misses it.
bool clip_to_bounds(const Bounds3& b, const Vec3& org, const Vec3& inv_dir, float& tmin, float& tmax) {
  if (b.empty()) return false;
  for (int a = 0; a < 3; ++a) {
    float t0 = (b.min[a] - org[a]) * inv_dir[a];
    float t1 = (b.max[a] - org[a]) * inv_dir[a];
    if (t0 > t1) std::swap(t0, t1);
    // NaN (origin on a slab face of an axis-parallel ray) leaves the interval unchanged.
    if (t0 > tmin) tmin = t0;
    if (t1 < tmax) tmax = t1;
  }
  return tmin <= tmax;
}

// Front-to-back traversal; `any` stops at the first hit in [tmin, tmax].
template <bool kAny>
DevHit traverse(const KdTree& tree, const DevPrimitive* tris, const DevRay& ray) {
  DevHit hit{ray.dir_tmax.w, ZK_MISS, 0.0f, 0.0f};
  const Vec3 org = ray_org(ray), dir = ray_dir(ray);
  const Vec3 inv_dir(1.0f / dir.x, 1.0f / dir.y, 1.0f / dir.z);
  const float ray_tmin = ray.org_tmin.w;
  float tmin = ray_tmin, tmax = ray.dir_tmax.w;
  if (!clip_to_bounds(tree.bounds, org, inv_dir, tmin, tmax)) return hit;

  struct Entry {
    zk_u32 node;
    float tmin, tmax;
  } stack[ZK_KD_MAX_DEPTH + 1];
  int top = 0;
  zk_u32 index = 0;
  for (;;) {
    if (hit.t < tmin) break;  // the closest hit lies before every node still to visit
    const DevKdNode node = tree.nodes[index];
    if (!zk_node_is_leaf(node)) {
      // Order the children along the ray; visit the far one only if the ray reaches it.
      const int axis = static_cast<int>(zk_node_axis(node));
      const float split = zk_node_split(node);
      const float t_plane = (split - org[axis]) * inv_dir[axis];
      // An origin on the plane counts as on the side the ray leaves: with t_plane = 0 both
      // sides are visited, so a triangle lying in the plane at t = 0 is still found.
      const bool below_first = org[axis] < split || (org[axis] == split && dir[axis] > 0.0f);
      const zk_u32 first = below_first ? index + 1 : zk_node_above_child(node);
      const zk_u32 second = below_first ? zk_node_above_child(node) : index + 1;
      if (std::isnan(t_plane)) {
        // A ray lying in the split plane: both sides, whole interval.
        stack[top++] = {second, tmin, tmax};
        index = first;
      } else if (t_plane > tmax || t_plane < 0.0f) {
        index = first;
      } else if (t_plane < tmin) {
        index = second;
      } else {
        stack[top++] = {second, t_plane, tmax};
        index = first;
        tmax = t_plane;
      }
      continue;
    }
    // Leaf: test its primitives against the whole ray interval, keep the closest.
    const zk_u32 count = zk_node_prim_count(node), offset = zk_node_prim_offset(node);
    for (zk_u32 i = 0; i < count; ++i) {
      const zk_u32 id = tree.leaf_primitives[offset + i];
      float t, u, v;
      if (intersect_primitive(tris[id], org, dir, ray_tmin, hit.t, t, u, v)) {
        if (zk_closer(t, id, hit.t, hit.id)) hit = {t, id, u, v};
        if (kAny) return hit;
      }
    }
    if (top == 0) break;
    --top;
    index = stack[top].node;
    tmin = stack[top].tmin;
    tmax = stack[top].tmax;
  }
  return hit;
}

}  // namespace

DevHit kd_closest(const KdTree& tree, const DevPrimitive* tris, const DevRay& ray) {
  DevHit h = traverse<false>(tree, tris, ray);
  if (h.id == ZK_MISS) h.t = ray.dir_tmax.w;
  return h;
}

bool kd_any(const KdTree& tree, const DevPrimitive* tris, const DevRay& ray) {
  return traverse<true>(tree, tris, ray).id != ZK_MISS;
}

DevHit brute_closest(const DevPrimitive* tris, size_t count, const DevRay& ray) {
  DevHit hit{ray.dir_tmax.w, ZK_MISS, 0.0f, 0.0f};
  const Vec3 org = ray_org(ray), dir = ray_dir(ray);
  for (size_t i = 0; i < count; ++i) {
    float t, u, v;
    if (intersect_primitive(tris[i], org, dir, ray.org_tmin.w, hit.t, t, u, v) &&
        zk_closer(t, static_cast<zk_u32>(i), hit.t, hit.id))
      hit = {t, static_cast<zk_u32>(i), u, v};
  }
  return hit;
}

}  // namespace zrak

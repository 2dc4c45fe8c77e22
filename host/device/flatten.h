// Scene + trees → the Dev* arrays the device reads. The only host code besides kernels/
// that knows the device layout (DESIGN §2).
#pragma once

#include <vector>

#include "host/accel/kdtree.h"
#include "host/scene/mesh.h"
#include "kernels/shared/zrak_shared.h"

namespace zrak {

// Wald's record of every triangle, indexed by triangle id (degenerate ones never hit).
std::vector<DevTriAccel> flatten_triangles(const Mesh& mesh);

// What the device reads: one record per leaf entry, in the tree's leaf order, each with its
// triangle id in b.w. A leaf's triangles then lie side by side, one load each, no index list.
std::vector<DevTriAccel> flatten_leaf_triangles(const std::vector<DevTriAccel>& by_id, const KdTree& tree);

DevKdInfo flatten_kd_info(const KdTree& tree);

}  // namespace zrak

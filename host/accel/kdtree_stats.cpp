// The kd-tree's build statistics as one line of text (KdBuildStats, kdtree.h).
#include <sstream>
#include <string>

#include "host/accel/kdtree.h"

namespace zrak {

std::string format_stats(const KdBuildStats& s) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(2);
  o << s.primitives << " primitives, " << s.nodes << " nodes, " << s.leaves << " leaves (" << s.empty_leaves
    << " empty), depth " << s.depth << "/" << s.max_depth << ", " << s.mean_leaf_primitives
    << " primitives per leaf, " << s.references << " references, SAH cost " << s.sah_cost << ", built in "
    << s.build_ms << " ms";
  return o.str();
}

}  // namespace zrak

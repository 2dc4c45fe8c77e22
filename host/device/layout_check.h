// The host's side of the layout contract in kernels/shared/zrak_shared.h.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace zrak {

// One row per ZK_LAYOUT entry: a struct's size and alignment, or a field's offset.
struct LayoutEntry {
  std::string what;    // "sizeof(DevRay)", "alignof(DevRay)", "offsetof(DevRay, dir_tmax)"
  uint32_t expected;   // the number written in the shared header (checked on the host at compile time)
};

// In the order the probe_layout kernel writes its numbers.
const std::vector<LayoutEntry>& layout_table();

}  // namespace zrak

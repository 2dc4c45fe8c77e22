#include "host/device/layout_check.h"

#include <cstddef>
#include <type_traits>

#include "kernels/shared/zrak_shared.h"

namespace zrak {

// The host compiler must lay every Dev struct out exactly as the shared header says.
#define ZK_CHECK_STRUCT(T, size, align)                                  \
  static_assert(sizeof(T) == (size), "sizeof(" #T ") != " #size);       \
  static_assert(alignof(T) == (align), "alignof(" #T ") != " #align);   \
  static_assert(std::is_trivially_copyable<T>::value, #T " must be trivially copyable");
#define ZK_CHECK_FIELD(T, field, offset) \
  static_assert(offsetof(T, field) == (offset), "offsetof(" #T ", " #field ") != " #offset);
ZK_LAYOUT(ZK_CHECK_STRUCT, ZK_CHECK_FIELD)
#undef ZK_CHECK_STRUCT
#undef ZK_CHECK_FIELD

const std::vector<LayoutEntry>& layout_table() {
#define ZK_ROW_STRUCT(T, size, align) {"sizeof(" #T ")", size}, {"alignof(" #T ")", align},
#define ZK_ROW_FIELD(T, field, offset) {"offsetof(" #T ", " #field ")", offset},
  static const std::vector<LayoutEntry> table = {ZK_LAYOUT(ZK_ROW_STRUCT, ZK_ROW_FIELD)};
#undef ZK_ROW_STRUCT
#undef ZK_ROW_FIELD
  return table;
}

}  // namespace zrak

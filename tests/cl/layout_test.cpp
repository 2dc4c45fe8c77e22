// The device compiler lays out every shared struct exactly as the host does.
#include <catch2/catch.hpp>

#include "host/cl/program.h"
#include "host/device/layout_check.h"
#include "kernels/shared/zrak_shared.h"
#include "tests/support/cl_fixture.h"

using namespace zrak;

TEST_CASE("device struct layouts match the shared header", "[cl]") {
  ClContext& cl = test_cl_context();
  const std::vector<LayoutEntry>& table = layout_table();
  REQUIRE(table.size() > 10);
  ClBuffer<zk_u32> out(cl, table.size() + 1);
  Kernel probe(cl.program(), "probe_layout");
  probe.set_args(out, static_cast<zk_u32>(table.size()));
  probe.run(cl, 1);
  const std::vector<zk_u32> device = out.download(cl);
  REQUIRE(device[table.size()] == table.size());  // the same entries on both sides
  for (size_t i = 0; i < table.size(); ++i) {
    CAPTURE(table[i].what, cl.device().name);
    CHECK(device[i] == table[i].expected);
  }
}

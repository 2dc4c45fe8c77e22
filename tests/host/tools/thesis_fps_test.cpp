// The thesis's FPS table that `zrak bench --demos` prints beside its own (tools/zrak/thesis_fps.h):
// the embedded CSV parses, its cells are the thesis's, blank cells report missing, and the
// parser refuses a malformed line by name and line.
#include <catch2/catch.hpp>

#include <string>

#include "host/core/check.h"
#include "tools/zrak/thesis_fps.h"

using namespace zrak;

TEST_CASE("thesis fps: the embedded table holds the thesis's cells", "[tools]") {
  const ThesisFpsTable& table = thesis_fps_table();
  // value_or(-1): a missing cell fails the Approx with a figure Catch can print.
  CHECK(table.rows().size() == 105);
  CHECK(table.find("terrain", "point light", 512, 16).value_or(-1.0) == Approx(2.5));
  CHECK(table.find("robot", "area light", 512, 512).value_or(-1.0) == Approx(0.09));
  CHECK(table.find("driving", "anti-aliasing", 512, 32).value_or(-1.0) == Approx(1.01));
  CHECK(table.find("terrain", "point light", 128, 8).value_or(-1.0) == Approx(21.1));
  // Blank in the thesis (it measured 8-pixel tiles only at 128² and 256²), and cells it
  // never had: no figure rather than 0.
  CHECK_FALSE(table.find("terrain", "point light", 512, 8).has_value());
  CHECK_FALSE(table.find("terrain", "point light", 32, 8).has_value());
  CHECK_FALSE(table.find("terrain", "point light + 4x AA", 512, 32).has_value());
  CHECK_FALSE(table.find("bunny", "point light", 512, 16).has_value());
  for (const ThesisFps& r : table.rows()) {
    CHECK((r.demo == "terrain" || r.demo == "driving" || r.demo == "robot"));
    CHECK(r.fps > 0.0);
  }
}

TEST_CASE("thesis fps: comments skipped, a malformed line named by file and line", "[tools]") {
  const ThesisFpsTable ok = ThesisFpsTable::parse("# a comment\ndemo,mode,size,tile,fps\n# another\n"
                                                  "terrain,area light,512,16,0.53\r\nrobot,anti-aliasing,512,8,3\n",
                                                  "t.csv");
  CHECK(ok.rows().size() == 2);
  CHECK(ok.find("terrain", "area light", 512, 16).value_or(-1.0) == Approx(0.53));
  CHECK(ok.find("robot", "anti-aliasing", 512, 8).value_or(-1.0) == Approx(3.0));

  auto error = [](const std::string& text) {
    try {
      ThesisFpsTable::parse(text, "t.csv");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string head = "# c\ndemo,mode,size,tile,fps\n";
  CHECK_THAT(error("terrain,point light,128,8,21.1\n"), Catch::StartsWith("t.csv:1: expected the header"));
  CHECK_THAT(error(head + "terrain,point light,128,8\n"), Catch::StartsWith("t.csv:3: 4 fields, expected 5"));
  CHECK_THAT(error(head + "terrain,point light,128,8,21.1,x\n"), Catch::StartsWith("t.csv:3: 6 fields"));
  CHECK_THAT(error(head + "terrain,point light,128,8,21.1\n\n"), Catch::StartsWith("t.csv:4: 1 fields"));
  CHECK_THAT(error(head + "terrain,spot light,128,8,21.1\n"), Catch::StartsWith("t.csv:3: mode 'spot light'"));
  CHECK_THAT(error(head + "terrain,point light,12x,8,21.1\n"), Catch::StartsWith("t.csv:3: size '12x'"));
  CHECK_THAT(error(head + "terrain,point light,128,0,21.1\n"), Catch::StartsWith("t.csv:3: tile 0 is not in"));
  CHECK_THAT(error(head + "terrain,point light,128,8,\n"), Catch::StartsWith("t.csv:3: fps ''"));
  CHECK_THAT(error(head + "terrain,point light,128,8,nan\n"), Catch::StartsWith("t.csv:3: fps 'nan'"));
  CHECK_THAT(error(head + "terrain,point light,128,8,-1\n"), Catch::StartsWith("t.csv:3: fps '-1'"));
  CHECK_THAT(error(head + "terrain,point light,128,8,0\n"), Catch::StartsWith("t.csv:3: fps '0'"));
  CHECK_THAT(error(head + ",point light,128,8,1\n"), Catch::StartsWith("t.csv:3: no demo name"));
  CHECK_THAT(error(head + "terrain,point light,128,8,1\nterrain,point light,128,8,2\n"),
             Catch::StartsWith("t.csv:4: a second row for terrain, point light, 128, tile 8"));
  CHECK_THAT(error(head), Catch::StartsWith("t.csv: no rows after the header"));
  CHECK_THAT(error("# only a comment\n"), Catch::StartsWith("t.csv: no header line"));
}

// The 2010 thesis's FPS tables (its §8.4.1) that `zrak bench --demos` prints beside its own
// figures. tools/zrak/thesis-fps.csv is embedded into the binary at build time
// (tools/zrak/CMakeLists.txt), so zrak needs no file at run time and works from any directory.
//
// The CSV: '#' comment lines, the header demo,mode,size,tile,fps, then one row per cell the
// thesis fills (it leaves some blank: those cells have no row). Modes are the thesis's:
// "point light", "area light", "anti-aliasing".
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace zrak {

// Where the thesis measured: every figure of the table comes from this machine.
inline constexpr const char* kThesisMachine = "Intel i7-920, 4 cores / 8 threads at 2.66 GHz";

struct ThesisFps {
  std::string demo, mode;  // "terrain", "driving", "robot"; "point light", "area light", "anti-aliasing"
  int size = 0, tile = 0;  // image side and tile side, in pixels
  double fps = 0.0;
};

class ThesisFpsTable {
 public:
  // Parses the CSV text; `name` is what errors call it. Anything but the format above (a
  // missing header, a wrong field count, a bad number, an unknown mode, a cell twice) throws
  // zrak::InputError naming name:line.
  static ThesisFpsTable parse(std::string_view text, const std::string& name);

  const std::vector<ThesisFps>& rows() const { return rows_; }
  // The thesis's figure for that cell; nullopt where the thesis has none.
  std::optional<double> find(std::string_view demo, std::string_view mode, int size, int tile) const;

 private:
  std::vector<ThesisFps> rows_;
};

// The embedded tools/zrak/thesis-fps.csv, parsed on first use. A malformed line there is a
// bug in zrak's sources: it throws, naming the file and line.
const ThesisFpsTable& thesis_fps_table();

}  // namespace zrak

#include "tools/zrak/thesis_fps.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

#include "host/core/check.h"
#include "thesis_fps_csv.h"  // generated: kThesisFpsCsv, the text of tools/zrak/thesis-fps.csv

namespace zrak {
namespace {

constexpr std::string_view kHeader = "demo,mode,size,tile,fps";
constexpr std::string_view kModes[] = {"point light", "area light", "anti-aliasing"};

bool all_digits(std::string_view s) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; });
}

// A side in pixels: digits only (no sign, no spaces), 1 … 16384 like the CLI's sizes.
int parse_side(std::string_view s, const std::string& name, long line, const char* what) {
  if (!all_digits(s) || s.size() > 5)
    throw InputError(name, line, std::string(what) + " '" + std::string(s) + "' is not a whole number of pixels");
  const int v = std::atoi(std::string(s).c_str());
  if (v < 1 || v > 16384)
    throw InputError(name, line, std::string(what) + " " + std::string(s) + " is not in 1..16384");
  return v;
}

// A plain positive decimal ("21.1", "0.09", "3"): no sign, exponent, nan or inf to slip through strtod.
double parse_fps(std::string_view s, const std::string& name, long line) {
  const size_t dot = s.find('.');
  const bool plain = dot == std::string_view::npos
                         ? all_digits(s)
                         : all_digits(s.substr(0, dot)) && all_digits(s.substr(dot + 1));
  const double v = plain ? std::strtod(std::string(s).c_str(), nullptr) : 0.0;
  if (!plain || !(v > 0.0) || !std::isfinite(v))
    throw InputError(name, line, "fps '" + std::string(s) + "' is not a positive decimal number");
  return v;
}

}  // namespace

ThesisFpsTable ThesisFpsTable::parse(std::string_view text, const std::string& name) {
  ThesisFpsTable table;
  bool header = false;
  long line_no = 0;
  size_t at = 0;
  while (at < text.size()) {
    const size_t end = std::min(text.find('\n', at), text.size());
    std::string_view line = text.substr(at, end - at);
    at = end + 1;
    ++line_no;
    // A checkout with CRLF line ends is the same table, not a malformed one.
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (!line.empty() && line.front() == '#') continue;
    if (!header) {
      if (line != kHeader)
        throw InputError(name, line_no,
                         "expected the header '" + std::string(kHeader) + "', found '" + std::string(line) + "'");
      header = true;
      continue;
    }
    std::vector<std::string_view> fields;
    for (size_t from = 0;;) {
      const size_t comma = line.find(',', from);
      fields.push_back(line.substr(from, comma == std::string_view::npos ? std::string_view::npos : comma - from));
      if (comma == std::string_view::npos) break;
      from = comma + 1;
    }
    if (fields.size() != 5)
      throw InputError(name, line_no, std::to_string(fields.size()) + " fields, expected 5 (" + std::string(kHeader) +
                                          "): '" + std::string(line) + "'");
    ThesisFps row;
    row.demo = std::string(fields[0]);
    row.mode = std::string(fields[1]);
    if (row.demo.empty()) throw InputError(name, line_no, "no demo name");
    if (std::find(std::begin(kModes), std::end(kModes), fields[1]) == std::end(kModes))
      throw InputError(name, line_no, "mode '" + row.mode + "' is not 'point light', 'area light' or 'anti-aliasing'");
    row.size = parse_side(fields[2], name, line_no, "size");
    row.tile = parse_side(fields[3], name, line_no, "tile");
    row.fps = parse_fps(fields[4], name, line_no);
    // Two figures for one cell would make the lookup pick one silently.
    if (table.find(row.demo, row.mode, row.size, row.tile))
      throw InputError(name, line_no, "a second row for " + row.demo + ", " + row.mode + ", " +
                                          std::to_string(row.size) + ", tile " + std::to_string(row.tile));
    table.rows_.push_back(std::move(row));
  }
  if (!header) throw InputError(name, "no header line '" + std::string(kHeader) + "'");
  if (table.rows_.empty()) throw InputError(name, "no rows after the header");
  return table;
}

std::optional<double> ThesisFpsTable::find(std::string_view demo, std::string_view mode, int size, int tile) const {
  for (const ThesisFps& r : rows_)
    if (r.demo == demo && r.mode == mode && r.size == size && r.tile == tile) return r.fps;
  return std::nullopt;
}

const ThesisFpsTable& thesis_fps_table() {
  static const ThesisFpsTable table =
      ThesisFpsTable::parse(kThesisFpsCsv, "tools/zrak/thesis-fps.csv (embedded in zrak)");
  return table;
}

}  // namespace zrak

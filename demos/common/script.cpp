#include "demos/common/script.h"

#include <sstream>

#include "demos/common/input.h"
#include "host/core/check.h"
#include "host/core/file_io.h"

namespace zrak::demo {

namespace {

const char* const kSettingNames[] = {"spp", "depth", "area_samples", "glossy_samples", "tile", "light", "speed", "seed"};

}  // namespace

std::vector<ScriptEvent> parse_script(const std::string& text, const std::string& path) {
  std::vector<ScriptEvent> events;
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream in(line);
    std::string word;
    if (!(in >> word)) continue;
    const auto fail = [&](const std::string& what) { throw InputError(path, number, what); };
    ScriptEvent e;
    e.line = number;
    if (word != "frame" || !(in >> e.frame) || e.frame < 0)
      fail("expected 'frame N <event>' with N >= 0, got '" + line + "'");
    std::string kind;
    if (!(in >> kind)) fail("frame " + std::to_string(e.frame) + ": no event after the frame number");
    const auto read_key = [&]() {
      std::string name;
      if (!(in >> name)) fail("'" + kind + "' needs a key name");
      const Key k = key_from_name(name);
      if (k == Key::kUnknown) fail("unknown key '" + name + "' (e.g. W, T, X, Tab, LeftBracket, F12, Up, 1)");
      e.key = static_cast<int>(k);
    };
    if (kind == "key") {
      e.kind = ScriptEvent::Kind::kKey;
      read_key();
    } else if (kind == "hold") {
      e.kind = ScriptEvent::Kind::kHold;
      read_key();
      if (!(in >> e.frames) || e.frames < 1) fail("'hold KEY M' needs a frame count M >= 1");
    } else if (kind == "shift") {
      e.kind = ScriptEvent::Kind::kShift;
    } else if (kind == "mouse") {
      e.kind = ScriptEvent::Kind::kMouse;
      if (!(in >> e.a.x >> e.a.y)) fail("'mouse DX DY' needs two numbers");
    } else if (kind == "camera") {
      e.kind = ScriptEvent::Kind::kCamera;
      if (!(in >> e.a.x >> e.a.y >> e.a.z >> e.b.x >> e.b.y >> e.b.z))
        fail("'camera PX PY PZ TX TY TZ' needs six numbers");
    } else if (kind == "set") {
      e.kind = ScriptEvent::Kind::kSet;
      if (!(in >> e.name >> e.value)) fail("'set NAME VALUE' needs a name and a value");
      bool known = false;
      for (const char* n : kSettingNames) known = known || e.name == n;
      if (!known) fail("unknown setting '" + e.name + "' (spp, depth, area_samples, glossy_samples, tile, light, speed, seed)");
      if (e.name == "light") {
        if (e.value != "point" && e.value != "area") fail("'set light' takes point or area");
      } else {
        std::istringstream v(e.value);
        double x = 0.0;
        std::string rest;
        if (!(v >> x) || (v >> rest) || x < 0.0) fail("'set " + e.name + "' takes a number >= 0, got '" + e.value + "'");
      }
    } else if (kind == "screenshot") {
      e.kind = ScriptEvent::Kind::kScreenshot;
    } else if (kind == "quit") {
      e.kind = ScriptEvent::Kind::kQuit;
    } else {
      fail("unknown event '" + kind + "' (key, hold, shift, mouse, camera, set, screenshot, quit)");
    }
    std::string extra;
    if (in >> extra) fail("unexpected '" + extra + "' after the event");
    events.push_back(e);
  }
  return events;
}

std::vector<ScriptEvent> load_script(const std::string& path) {
  const std::vector<char> bytes = read_file(path);
  return parse_script(std::string(bytes.begin(), bytes.end()), path);
}

}  // namespace zrak::demo

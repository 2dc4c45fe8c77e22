// make_demo / demo_names (demos/common/demo.h).
#include "demos/common/demo.h"
#include "demos/scenes/demo_scenes.h"
#include "host/core/check.h"

namespace zrak::demo {

std::vector<std::string> demo_names() { return {"terrain", "driving", "robot"}; }

std::unique_ptr<Demo> make_demo(const std::string& name, const std::string& model, Skinning skinning) {
  if (!model.empty() && name != "robot")
    throw Error("demo '" + name + "' takes no model (only 'robot' does)");
  if (name == "terrain") return make_terrain_demo();
  if (name == "driving") return make_driving_demo();
  if (name == "robot") return make_robot_demo(model, skinning);
  std::string names;
  for (const std::string& n : demo_names()) names += (names.empty() ? "" : ", ") + n;
  throw Error("unknown demo '" + name + "' (the demos: " + names + ")");
}

}  // namespace zrak::demo

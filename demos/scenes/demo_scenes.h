// The demos' factories behind make_demo (demo_registry.cpp), one per file.
#pragma once

#include <memory>
#include <string>

#include "demos/common/demo.h"

namespace zrak::demo {

std::unique_ptr<Demo> make_terrain_demo();
std::unique_ptr<Demo> make_driving_demo();
// `model`: any MS3D/glTF character instead of RobotExpressive ("" for the robot).
std::unique_ptr<Demo> make_robot_demo(const std::string& model, Skinning skinning = kDefaultSkinning);

}  // namespace zrak::demo

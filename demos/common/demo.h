// The three interactive demos' scenes (the 2010 thesis's: primitives over a terrain, a
// drivable car, an animated robot), independent of any window: the window app
// (demos/common/app.h), headless runs, `zrak bench --demos` and the tests all drive a Demo
// the same way.
//
//   std::unique_ptr<Demo> demo = make_demo("terrain");
//   AnimatedScene scene = demo->build();           // geometry, materials, lights, camera
//   Renderer renderer(cl, scene.scene);
//   for (each frame) {
//     demo->update(t, input, scene);               // moves instances (and the camera, lights)
//     renderer.set_instances(scene.scene.instances); renderer.set_camera(scene.scene.camera);
//     renderer.set_lights(scene.scene.lights);
//     renderer.render(scene.scene.settings);
//   }
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "host/core/math.h"
#include "host/animated/animated_scene.h"

namespace zrak::demo {

// What the user asks of the demo this frame, already mapped from keys (demos/common/input.h).
// Camera motion, light type, depth, samples, AA and tile size are the app's business, not
// the demo's.
struct DemoInput {
  double dt = 0.0;          // seconds since the previous frame
  float throttle = 0.0f;    // driving: -1 (brake/reverse) … 1 (accelerate)
  float steer = 0.0f;       // driving: -1 (left) … 1 (right)
  Vec3 light_move{0.0f};    // terrain: move the light by this (world units per second)
  int clip = -1;            // robot: ≥ 0 switches to that clip (only on the frame its key is pressed)
  bool cycle_clips = false; // robot: play every clip in turn (a level: true while cycling is on;
                            // C toggles it, a number key turns it off)
};

class Demo {
 public:
  virtual ~Demo() = default;
  virtual std::string name() const = 0;         // "terrain", "driving", "robot"
  virtual std::string description() const = 0;  // one line for --help and the HUD
  // The scene at time 0, its settings sized for interactive use (depth 3, …).
  virtual AnimatedScene build() = 0;
  // Moves what moves for time t (seconds since start; frame-rate independent): writes
  // scene.scene.instances, and the camera when the demo's camera follows something.
  virtual void update(double t, const DemoInput& input, AnimatedScene& scene) = 0;
  // Whether the app's free camera is off (the demo places the camera itself).
  virtual bool camera_follows() const { return false; }
};

// "terrain", "driving", "robot"; `model` (robot only): any MS3D/glTF character instead of
// RobotExpressive; `skinning` (robot only): how its skin follows the bones. Throws
// zrak::Error naming the demos for an unknown name.
std::unique_ptr<Demo> make_demo(const std::string& name, const std::string& model = "",
                                Skinning skinning = kDefaultSkinning);
std::vector<std::string> demo_names();

}  // namespace zrak::demo

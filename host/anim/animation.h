// Hierarchical (skeletal) animation on the host: keyframed clips, a skeleton of nodes, and a
// character that plays its clips in time (docs/architecture.md, "Moving content"). Loaders:
// character_import.h.
//
// How to use:
//   Character c = load_character("scenes/characters/RobotExpressive.glb", scene, &parts);
//   c.play("Walking");                 // or c.play(3), or c.cycle_all()
//   std::vector<glm::mat4> world = c.pose(seconds);   // world_from_node, one per node
//   // instance i of part p: world_from_object = world[parts.part_node[p]]
//
// Conventions: times in seconds; a node's local transform is T · R · S (glTF's order);
// world = parent's world × local; nodes are stored parents before children.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "host/core/math.h"

namespace zrak {

// How a track's value moves between two keys (glTF's sampler interpolation).
enum class Interpolation {
  kStep,         // the earlier key's value until the next key
  kLinear,       // lerp; slerp (shortest arc) for rotations
  kCubicSpline,  // glTF CUBICSPLINE: Hermite with per-key in/out tangents
};

// One animated property of one node. times: seconds, strictly increasing. values: one per key,
// or for kCubicSpline three per key in glTF's order (in-tangent, value, out-tangent).
// Before the first key the first value holds, after the last the last one.
template <typename T>
struct Track {
  Interpolation mode = Interpolation::kLinear;
  std::vector<double> times;
  std::vector<T> values;

  bool empty() const { return times.empty(); }
};

// Track values at time t (rotations normalised).
Vec3 sample(const Track<Vec3>& track, double t);
glm::quat sample(const Track<glm::quat>& track, double t);

// A node's local transform as translation, rotation, scale: matrix() = T · R · S.
struct LocalTransform {
  Vec3 translation{0.0f};
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  // (w, x, y, z)
  Vec3 scale{1.0f};

  glm::mat4 matrix() const;
};

// The tracks of one node in a clip; an empty track leaves that part of the pose alone.
struct NodeChannel {
  int node = 0;  // index into Skeleton::nodes
  Track<Vec3> translation;
  Track<glm::quat> rotation;
  Track<Vec3> scale;
};

// A named motion. It plays the tracks' times [start, start + duration]: a clip cut from a
// longer take (MS3D's one timeline) shares that take's tracks with its own start.
struct Clip {
  std::string name;
  double start = 0.0;     // seconds into the tracks where the clip begins
  double duration = 0.0;  // seconds, >= 0
  std::vector<NodeChannel> channels;

  // Overwrites the channels' nodes in `local` with their values at clip time t (unwrapped:
  // t outside [0, duration] holds the end keys).
  void apply(double t, std::vector<LocalTransform>& local) const;
};

struct SkeletonNode {
  std::string name;
  int parent = -1;  // index of the parent node (< this node's index); -1 for a root
  LocalTransform rest;
};

// A node hierarchy, parents before children. A node without a channel keeps its rest pose.
struct Skeleton {
  std::vector<SkeletonNode> nodes;

  // Index of the first node called `name`, or -1.
  int find(const std::string& name) const;
  std::vector<LocalTransform> rest_pose() const;
  // world_from_node per node for the given local transforms (one per node).
  std::vector<glm::mat4> world(const std::vector<LocalTransform>& local) const;
};

// A skeleton and its clips, played in time independently of the frame rate: one clip in a
// loop (the default: clip 0), or every clip one after the other, looping over the whole
// sequence. Clip time wraps with fmod, so t = duration shows the pose of t = 0; with no clips
// (or only empty ones) the rest pose is shown.
class Character {
 public:
  Skeleton skeleton;
  std::vector<Clip> clips;

  void play(size_t clip);              // loops clips[clip]; throws Error when out of range
  void play(const std::string& name);  // by name; throws Error naming the clips there are
  void cycle_all();                    // clips 0, 1, 2, … each once, then again
  bool cycling() const { return cycle_; }
  size_t playing() const { return playing_; }  // the clip play() chose

  // Which clip shows at `seconds` and how far into it.
  struct ClipTime {
    int clip = -1;  // -1: none (rest pose)
    double time = 0.0;
  };
  ClipTime clip_at(double seconds) const;

  std::vector<LocalTransform> local_pose(double seconds) const;
  std::vector<glm::mat4> pose(double seconds) const;  // world_from_node per node

 private:
  size_t playing_ = 0;
  bool cycle_ = false;
};

}  // namespace zrak

// The thesis's second demo: a drivable car. BART Kitchen's toy car (car_body.aff,
// car_wheel.aff, placed as car.aff places them), scaled to a 4 m car: the body one
// sub-scene (red paint reflective, its blue-tinted window mesh made refractive glass), one
// wheel sub-scene under four instances that spin with the distance travelled (angle =
// distance / radius), the front two steering. A bicycle model drives it (throttle, steer);
// the camera follows behind. Around it: a textured ground plane with a ring road, crates,
// spheres and a teapot; ~20K triangles. With no input the car cruises round the ring.
#include <algorithm>
#include <cmath>

#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "demos/common/demo.h"
#include "demos/scenes/demo_scenes.h"
#include "demos/scenes/procedural.h"
#include "host/core/check.h"
#include "host/animated/aff.h"
#include "host/scene/mesh.h"

namespace zrak::demo {
namespace {

constexpr float kCarLength = 4.2f;      // metres, bumper to bumper
constexpr float kRingRadius = 14.0f;    // the road's centre line, around the origin
constexpr float kCruiseSpeed = 4.0f;    // m/s with no input
constexpr float kMaxSpeed = 16.0f, kMaxReverse = -5.0f;
constexpr float kAcceleration = 6.0f, kBrake = 10.0f;  // m/s²
constexpr float kMaxSteer = 0.55f;      // radians at the front wheels
constexpr float kSteerRate = 2.5f;      // radians per second the wheels turn towards the input
constexpr double kStep = 1.0 / 240.0;   // integration substep (frame-rate independence)

// Where car.aff puts the pieces, in the car's own units (inside its 40× scale).
constexpr float kBodyLift = 0.000425f, kWheelY = -0.00055f;
constexpr float kFrontX = 0.00210711f, kRearX = -0.00198289f, kWheelZ = 0.00146f;

// Ground texture over the whole plane: grass with noise, an asphalt ring road with a dashed
// centre line, a paved square in the middle.
constexpr float kGroundSize = 120.0f;
constexpr int kGroundGrid = 48;      // 4,608 triangles
constexpr float kDriveLimit = 36.0f;  // the car stays within |x|, |z| ≤ this (the flat part)
constexpr int kLampPosts = 12;

// Flat where the car drives; hills rise towards the plane's edges.
float ground_height(float x, float z) {
  const float d = std::max(std::fabs(x), std::fabs(z));
  return 9.0f * glm::smoothstep(42.0f, 60.0f, d) * (0.4f + 0.6f * fbm(0.05f * x + 3.1f, 0.05f * z + 8.2f, 3, 19u));
}
Vec3 ground_colour(float u, float v) {
  const float x = (u - 0.5f) * kGroundSize, z = (0.5f - v) * kGroundSize;
  const float n = fbm(0.8f * x, 0.8f * z, 3, 41u);
  Vec3 c = glm::mix(Vec3(0.12f, 0.28f, 0.07f), Vec3(0.28f, 0.42f, 0.12f), n);
  const float r = std::sqrt(x * x + z * z);
  const float road = 1.0f - glm::smoothstep(3.0f, 3.3f, std::fabs(r - kRingRadius));
  const Vec3 asphalt = Vec3(0.09f, 0.09f, 0.10f) * (0.8f + 0.5f * fbm(6.0f * x, 6.0f * z, 2, 7u));
  c = glm::mix(c, asphalt, road);
  const float angle = std::atan2(z, x) * kRingRadius;  // arc length along the ring
  const bool dash = std::fmod(angle + 1000.0f, 3.0f) < 1.6f;
  if (dash && std::fabs(r - kRingRadius) < 0.12f) c = Vec3(0.85f, 0.85f, 0.8f);
  if (std::fabs(std::fabs(r - kRingRadius) - 2.8f) < 0.1f) c = Vec3(0.8f, 0.8f, 0.75f);  // edge lines
  if (std::max(std::fabs(x), std::fabs(z)) < 5.0f) {  // paving under the teapot
    const bool tile = (int(std::floor(x)) + int(std::floor(z))) & 1;
    c = (tile ? Vec3(0.55f, 0.52f, 0.48f) : Vec3(0.42f, 0.40f, 0.37f)) * (0.9f + 0.2f * n);
  }
  return c;
}

class DrivingDemo final : public Demo {
 public:
  std::string name() const override { return "driving"; }
  std::string description() const override {
    return "BART's toy car, reflective with glass windows, driven by a bicycle model round a ring road";
  }
  bool camera_follows() const override { return true; }

  AnimatedScene build() override {
    AnimatedScene a;
    Scene& s = a.scene;
    s.source = "demo:driving";

    // --- The car's pieces, from BART's files.
    AffScene body_aff = load_aff(asset_path("scenes/bart/kitchen/aff/car_body.aff"));
    AffScene wheel_aff = load_aff(asset_path("scenes/bart/kitchen/aff/car_wheel.aff"));
    std::vector<uint32_t> body_materials;
    std::vector<MeshObject> body = merge_meshes(s, std::move(body_aff.scene), nullptr, &body_materials);
    std::vector<MeshObject> wheel = merge_meshes(s, std::move(wheel_aff.scene));
    if (body.empty() || wheel.empty()) throw Error("driving demo: the toy car's body or wheel has no meshes");

    const Bounds3 raw_body = mesh_bounds(body);
    const Bounds3 raw_wheel = mesh_bounds(wheel);
    const float s_car = kCarLength / raw_body.extent().x;
    wheel_radius_ = 0.5f * s_car * std::max(raw_wheel.extent().x, raw_wheel.extent().y);
    // Car space: metres, origin on the ground under the axles' midpoint, +x forward, +y up, −z left.
    const float ground_lift = wheel_radius_ - s_car * kWheelY;  // wheel bottoms at y = 0
    const float mid_x = 0.5f * (kFrontX + kRearX);
    const glm::mat4 car_from_aff = glm::translate(glm::mat4(1.0f), Vec3(-mid_x * s_car, ground_lift, 0.0f)) * scale(s_car);
    wheelbase_ = s_car * (kFrontX - kRearX);
    for (int k = 0; k < 4; ++k) {
      const bool front = k < 2, left = (k % 2) == 0;
      wheel_at_[k] = Vec3(car_from_aff * glm::vec4((front ? kFrontX : kRearX), kWheelY, left ? -kWheelZ : kWheelZ, 1.0f));
    }

    // Materials: the red paint reflects, the chrome more; the blue-tinted mesh (the windows)
    // becomes glass. BART's materials are told apart by their diffuse colour.
    for (size_t i = 1; i < body_materials.size(); ++i) {
      Material& m = s.materials[body_materials[i]];
      const Vec3 c = m.color.constant;
      if (c.z > 2.0f * std::max(c.x, c.y) && c.z > 0.0f) {  // blue tint: the windows
        m.name = "car glass";
        m.color = MaterialParam::rgb(Vec3(0.2f, 0.25f, 0.3f));
        m.kd = MaterialParam::value(0.05f);
        m.ks = MaterialParam::value(0.8f);
        m.shininess = MaterialParam::value(150.0f);
        m.kr = MaterialParam::value(0.15f);
        m.kt = MaterialParam::value(0.8f);
        m.ior = MaterialParam::value(1.5f);
        m.absorption = MaterialParam::rgb(Vec3(0.3f, 0.2f, 0.1f));
        windows_found_ = true;
      } else if (c.x > 0.3f && c.y < 0.1f) {  // red paint
        m.name = "car paint";
        m.ks = MaterialParam::value(0.5f);
        m.shininess = MaterialParam::value(90.0f);
        m.kr = MaterialParam::value(0.25f);
      } else if (c.x > 0.4f && std::fabs(c.x - c.z) < 0.05f) {  // light grey: chrome trim
        m.name = "car chrome";
        m.kr = MaterialParam::value(0.6f);
        m.ks = MaterialParam::value(0.7f);
      } else {
        m.kr = MaterialParam::value(std::min(m.kr.constant.x, 0.1f));
      }
    }
    SubScene body_sub;
    body_sub.name = "car body";
    for (MeshObject& m : body) {
      m.world_from_object = car_from_aff * glm::translate(glm::mat4(1.0f), Vec3(0.0f, kBodyLift, 0.0f)) * m.world_from_object;
      body_sub.meshes.push_back(std::move(m));
    }
    SubScene wheel_sub;
    wheel_sub.name = "car wheel";
    const Vec3 wc = raw_wheel.center();
    for (MeshObject& m : wheel) {  // centred on its hub, in metres; the axle along z
      m.world_from_object = scale(s_car) * glm::translate(glm::mat4(1.0f), -wc) * m.world_from_object;
      wheel_sub.meshes.push_back(std::move(m));
    }
    body_instance_ = add_instance(s, "car_body", add_sub_scene(s, std::move(body_sub)));
    const uint32_t wheel_index = add_sub_scene(s, std::move(wheel_sub));
    const char* wheel_names[4] = {"wheel_front_left", "wheel_front_right", "wheel_rear_left", "wheel_rear_right"};
    for (int k = 0; k < 4; ++k) wheel_instance_[k] = add_instance(s, wheel_names[k], wheel_index);

    // --- The world around it (static).
    Material ground;
    ground.name = "ground";
    ground.color = MaterialParam::rgb(Vec3(1.0f));
    ground.color.texture = add_texture(s, procedural_texture("demo:driving/ground", 1024, 1024, 3, ground_colour));
    ground.ks = MaterialParam::value(0.05f);
    s.meshes.push_back(mesh_object("ground", heightfield(kGroundGrid, kGroundSize, ground_height), add_material(s, ground)));

    // Lamp posts along the outside of the ring.
    Material post;
    post.name = "painted metal";
    post.color = MaterialParam::rgb(Vec3(0.15f, 0.3f, 0.2f));
    post.ks = MaterialParam::value(0.5f);
    post.shininess = MaterialParam::value(40.0f);
    post.kr = MaterialParam::value(0.1f);
    const uint32_t post_m = add_material(s, post);
    Material lamp = post;
    lamp.name = "lamp glass";
    lamp.color = MaterialParam::rgb(Vec3(1.0f, 0.95f, 0.7f));
    lamp.kd = MaterialParam::value(1.0f);
    const uint32_t lamp_m = add_material(s, lamp);
    const Mesh pole = helix_tube(0.0f, 4.5f, 0.0f, 0.09f, 6, 10);  // a straight tube
    for (int k = 0; k < kLampPosts; ++k) {
      const float ang = glm::two_pi<float>() * (k + 0.25f) / kLampPosts;
      const float r = kRingRadius + 3.8f;
      const Vec3 at(r * std::cos(ang), 0.0f, -r * std::sin(ang));
      s.meshes.push_back(mesh_object("lamp post", pole, post_m, translate(at)));
      s.meshes.push_back(mesh_object("lamp", box(Vec3(0.25f, 0.18f, 0.25f)), lamp_m, translate(at + Vec3(0, 4.6f, 0)) * rotate_y(ang)));
    }

    Material crate;
    crate.name = "crate";
    crate.color = MaterialParam::rgb(Vec3(1.0f));
    crate.color.texture = add_texture(s, procedural_texture("demo:driving/crate", 64, 64, 3, [](float u, float v) {
      const float plank = std::fabs(std::fmod(v * 5.0f, 1.0f) - 0.5f) > 0.45f ? 0.55f : 1.0f;
      const float frame = (u < 0.08f || u > 0.92f || v < 0.08f || v > 0.92f) ? 0.7f : 1.0f;
      return Vec3(0.55f, 0.38f, 0.2f) * plank * frame * (0.85f + 0.3f * fbm(u * 8.0f, v * 40.0f, 2, 3u));
    }));
    crate.ks = MaterialParam::value(0.1f);
    const uint32_t crate_m = add_material(s, crate);
    Material stone;
    stone.name = "stone";
    stone.color = MaterialParam::rgb(Vec3(0.6f, 0.58f, 0.55f));
    const uint32_t stone_m = add_material(s, stone);
    // Crates in stacks along both sides of the ring, at fixed angles.
    const float crate_angles[] = {0.3f, 1.2f, 2.0f, 2.9f, 3.7f, 4.5f, 5.4f};
    for (float ang : crate_angles) {
      const float side = (int(ang * 10.0f) % 2) ? kRingRadius + 5.0f : kRingRadius - 5.0f;
      const Vec3 at(side * std::cos(ang), 0.0f, -side * std::sin(ang));
      s.meshes.push_back(mesh_object("crate", box(Vec3(0.6f)), crate_m, translate(at + Vec3(0, 0.6f, 0)) * rotate_y(ang)));
      s.meshes.push_back(mesh_object("crate", box(Vec3(0.6f)), crate_m,
                                     translate(at + Vec3(1.3f * std::cos(ang), 0.6f, -1.3f * std::sin(ang))) * rotate_y(ang + 0.4f)));
      s.meshes.push_back(mesh_object("crate", box(Vec3(0.5f)), crate_m,
                                     translate(at + Vec3(0.3f * std::cos(ang), 1.7f, -0.3f * std::sin(ang))) * rotate_y(ang + 0.9f)));
    }
    // The teapot on a plinth in the middle, mirror and glass balls around it.
    Mesh teapot = load_mesh(asset_path("tests/data/teapot/teapot.obj"));
    const Bounds3 tb = teapot.bounds();
    const float tscale = 2.5f / tb.extent().y;
    Material gold;
    gold.name = "gold";
    gold.color = MaterialParam::rgb(Vec3(0.9f, 0.7f, 0.3f));
    gold.kd = MaterialParam::value(0.6f);
    gold.ks = MaterialParam::value(0.7f);
    gold.shininess = MaterialParam::value(60.0f);
    gold.kr = MaterialParam::value(0.4f);
    s.meshes.push_back(mesh_object("plinth", box(Vec3(2.0f, 0.4f, 2.0f)), stone_m, translate(Vec3(0, 0.4f, 0))));
    s.meshes.push_back(mesh_object("teapot", std::move(teapot), add_material(s, gold),
                                   translate(Vec3(0, 0.8f, 0)) * scale(tscale) *
                                       translate(Vec3(-tb.center().x, -tb.min.y, -tb.center().z))));
    Material mirror;
    mirror.name = "mirror";
    mirror.color = MaterialParam::rgb(Vec3(0.9f));
    mirror.kd = MaterialParam::value(0.1f);
    mirror.ks = MaterialParam::value(0.8f);
    mirror.shininess = MaterialParam::value(200.0f);
    mirror.kr = MaterialParam::value(0.85f);
    Material glass = mirror;
    glass.name = "glass";
    glass.kr = MaterialParam::value(0.08f);
    glass.kt = MaterialParam::value(0.9f);
    glass.ior = MaterialParam::value(1.5f);
    glass.absorption = MaterialParam::rgb(Vec3(0.05f, 0.1f, 0.2f));
    const uint32_t mirror_m = add_material(s, mirror), glass_m = add_material(s, glass);
    for (int k = 0; k < 6; ++k) {
      const float ang = 0.5f + k * glm::two_pi<float>() / 6.0f;
      const float r = (k % 2) ? kRingRadius + 6.5f : kRingRadius - 6.5f;
      Sphere sp;
      sp.name = "ball";
      sp.radius = 1.0f;
      sp.center = Vec3(r * std::cos(ang), 1.0f, -r * std::sin(ang));
      sp.material = (k % 2) ? mirror_m : glass_m;
      s.spheres.push_back(sp);
    }

    s.lights.push_back(panel_light("sun", Vec3(1.0f, 0.97f, 0.9f), Vec3(20.0f, 40.0f, 25.0f), 6.0f));

    s.settings.width = s.settings.height = 512;
    s.settings.max_depth = 3;
    s.settings.ambient = Vec3(0.15f);
    s.settings.background = Vec3(0.5f, 0.65f, 0.9f);
    reset();
    update(0.0, DemoInput{}, a);
    return a;
  }

  void update(double t, const DemoInput& input, AnimatedScene& a) override {
    if (t < state_.t) reset();  // time went back (a restart, a test): drive again from 0
    if (input.throttle != 0.0f || input.steer != 0.0f) manual_ = true;
    while (state_.t < t) {
      const double h = std::min(kStep, t - state_.t);
      step(static_cast<float>(h), input);
      state_.t += h;
    }
    state_.t = t;
    place(a.scene);
  }

  // The car's state (for the tests and the HUD).
  Vec3 position() const { return state_.position; }

 private:
  struct State {
    double t = 0.0;
    Vec3 position{0.0f};
    float heading = 0.0f;   // radians about +y; forward = (cos, 0, −sin)
    float speed = 0.0f;     // m/s along forward
    float steer = 0.0f;     // front wheel angle, radians (positive: left)
    double distance = 0.0;  // signed, travelled
  };

  void reset() {
    state_ = State{};
    // Start on the ring, heading along it (counter-clockwise seen from above: to the left).
    state_.position = Vec3(0.0f, 0.0f, kRingRadius);
    state_.heading = 0.0f;
    state_.speed = kCruiseSpeed;
    manual_ = false;
  }

  void step(float h, const DemoInput& input) {
    State& c = state_;
    float target_steer;
    if (!manual_) {
      target_steer = std::atan(wheelbase_ / kRingRadius);  // the ring's curvature, to the left
      c.speed += (kCruiseSpeed - c.speed) * std::min(1.0f, h);
    } else {
      target_steer = -input.steer * kMaxSteer;
      if (input.throttle > 0.0f) {
        c.speed += input.throttle * kAcceleration * h;
      } else if (input.throttle < 0.0f) {
        c.speed += input.throttle * (c.speed > 0.0f ? kBrake : kAcceleration) * h;
      } else {
        c.speed -= c.speed * 0.3f * h;  // rolling resistance
      }
      c.speed = std::clamp(c.speed, kMaxReverse, kMaxSpeed);
    }
    const float ds = kSteerRate * h;
    c.steer += std::clamp(target_steer - c.steer, -ds, ds);
    // Bicycle model about the rear axle: yaw rate = v · tan δ / L.
    const float yaw = c.speed * std::tan(c.steer) / wheelbase_;
    const float mid = c.heading + 0.5f * yaw * h;
    c.position += c.speed * h * Vec3(std::cos(mid), 0.0f, -std::sin(mid));
    c.heading += yaw * h;
    c.distance += double(c.speed) * h;
    // The flat ground ends where the hills begin: the car slides along that edge.
    c.position.x = std::clamp(c.position.x, -kDriveLimit, kDriveLimit);
    c.position.z = std::clamp(c.position.z, -kDriveLimit, kDriveLimit);
  }

  void place(Scene& s) const {
    const State& c = state_;
    // The model's origin is the axles' midpoint; the bicycle model's reference is the rear axle.
    const Vec3 forward(std::cos(c.heading), 0.0f, -std::sin(c.heading));
    const glm::mat4 world_from_car = translate(c.position + 0.5f * wheelbase_ * forward) * rotate_y(c.heading);
    s.instances.at(body_instance_).world_from_object = world_from_car;
    const float spin = -static_cast<float>(std::fmod(c.distance / wheel_radius_, glm::two_pi<double>()));
    for (int k = 0; k < 4; ++k) {
      const bool front = k < 2, right = (k % 2) == 1;
      glm::mat4 m = world_from_car * translate(wheel_at_[k]);
      if (front) m = m * rotate_y(c.steer);
      m = glm::rotate(m, spin, Vec3(0.0f, 0.0f, 1.0f));
      if (right) m = m * rotate_y(glm::pi<float>());  // car.aff mirrors the right wheels
      s.instances.at(wheel_instance_[k]).world_from_object = m;
    }
    // Follow from behind, above and a little to the left (so the left wheels show), looking
    // a little ahead of the car.
    const Vec3 centre = Vec3(world_from_car[3]);
    const Vec3 left(forward.z, 0.0f, -forward.x);  // −z at heading 0
    s.camera = look_at(centre - 8.0f * forward + 3.5f * left + Vec3(0.0f, 3.2f, 0.0f),
                       centre + 1.5f * forward + Vec3(0.0f, 0.7f, 0.0f), 50.0f);
  }

  float wheel_radius_ = 0.3f, wheelbase_ = 2.5f;
  Vec3 wheel_at_[4];
  size_t body_instance_ = 0, wheel_instance_[4] = {0, 0, 0, 0};
  bool windows_found_ = false, manual_ = false;
  State state_;
};

}  // namespace

std::unique_ptr<Demo> make_driving_demo() { return std::make_unique<DrivingDemo>(); }

}  // namespace zrak::demo

#include "host/accel/embree_reference.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <limits>
#include <mutex>
#include <system_error>
#include <thread>

#if defined(__x86_64__) || defined(__i386__)
#include <xmmintrin.h>
#endif

#include "host/core/check.h"

namespace zrak {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

const char* embree_error_name(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE: return "RTC_ERROR_NONE";
    case RTC_ERROR_UNKNOWN: return "RTC_ERROR_UNKNOWN";
    case RTC_ERROR_INVALID_ARGUMENT: return "RTC_ERROR_INVALID_ARGUMENT";
    case RTC_ERROR_INVALID_OPERATION: return "RTC_ERROR_INVALID_OPERATION";
    case RTC_ERROR_OUT_OF_MEMORY: return "RTC_ERROR_OUT_OF_MEMORY";
    case RTC_ERROR_UNSUPPORTED_CPU: return "RTC_ERROR_UNSUPPORTED_CPU";
    case RTC_ERROR_CANCELLED: return "RTC_ERROR_CANCELLED";
  }
  return "RTC_ERROR_(unknown code)";
}

// Embree asks every thread that traces to flush denormals to zero (its tutorials do the
// same); the previous mode comes back when the scope ends, so callers are not affected.
class DenormalsFlushed {
 public:
#if defined(__x86_64__) || defined(__i386__)
  DenormalsFlushed() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | 0x8040u); }  // FTZ | DAZ
  ~DenormalsFlushed() { _mm_setcsr(saved_); }

 private:
  unsigned saved_;
#endif
};

// Calls body(begin, end) for consecutive blocks of `block` items covering [0, count), on
// one thread per hardware thread (the caller is one of them); each thread takes the next
// block from a shared counter. If the system will not give us a thread we go on with
// fewer: the work still gets done.
template <typename Body>
void parallel_blocks(size_t count, size_t block, const Body& body) {
  const size_t blocks = (count + block - 1) / block;
  if (blocks == 0) return;
  const size_t threads =
      std::min<size_t>(std::max(1u, std::thread::hardware_concurrency()), blocks);
  std::atomic<size_t> next{0};
  const auto worker = [&] {
    const DenormalsFlushed ftz;
    (void)ftz;
    for (size_t b; (b = next.fetch_add(1, std::memory_order_relaxed)) < blocks;)
      body(b * block, std::min(count, (b + 1) * block));
  };

  std::vector<std::thread> helpers;
  helpers.reserve(threads - 1);
  try {
    while (helpers.size() + 1 < threads) helpers.emplace_back(worker);
  } catch (const std::system_error&) {
  }
  worker();
  for (std::thread& t : helpers) t.join();
}

// --- DevRay/DevHit <-> Embree records ------------------------------------------------------

void set_ray(RTCRay& e, const DevRay& r) {
  e.org_x = r.org_tmin.x;
  e.org_y = r.org_tmin.y;
  e.org_z = r.org_tmin.z;
  e.tnear = r.org_tmin.w;
  e.dir_x = r.dir_tmax.x;
  e.dir_y = r.dir_tmax.y;
  e.dir_z = r.dir_tmax.z;
  e.time = 0.0f;
  e.tfar = r.dir_tmax.w;
  e.mask = ~0u;
  e.id = 0;
  e.flags = 0;
}

void set_ray(RTCRay16& e, int k, const DevRay& r) {
  e.org_x[k] = r.org_tmin.x;
  e.org_y[k] = r.org_tmin.y;
  e.org_z[k] = r.org_tmin.z;
  e.tnear[k] = r.org_tmin.w;
  e.dir_x[k] = r.dir_tmax.x;
  e.dir_y[k] = r.dir_tmax.y;
  e.dir_z[k] = r.dir_tmax.z;
  e.time[k] = 0.0f;
  e.tfar[k] = r.dir_tmax.w;
  e.mask[k] = ~0u;
  e.id[k] = 0;
  e.flags[k] = 0;
}

DevHit to_hit(float tfar, unsigned geom_id, unsigned prim_id, float u, float v) {
  if (geom_id == RTC_INVALID_GEOMETRY_ID) return DevHit{0.0f, ZK_MISS, 0.0f, 0.0f};
  return DevHit{tfar, prim_id, u, v};
}

// rtcOccluded* marks an occluded ray by setting tfar to -infinity.
zk_u32 to_occluded(float tfar) { return tfar == -std::numeric_limits<float>::infinity() ? 1u : 0u; }

// A packet of up to 16 consecutive rays: `lanes` valid ones, the rest masked off (they
// repeat the last valid ray so that no lane holds garbage).
template <typename Packet>
void fill_packet(Packet& packet, int (&valid)[16], const DevRay* rays, size_t lanes) {
  for (int k = 0; k < 16; ++k) {
    const size_t i = std::min(static_cast<size_t>(k), lanes - 1);
    valid[k] = static_cast<size_t>(k) < lanes ? -1 : 0;
    set_ray(packet, k, rays[i]);
  }
}

// --- The two queries, each for one ray and for a packet of 16 -----------------------------

struct ClosestQuery {
  using Result = DevHit;

  static void one(RTCScene scene, RTCIntersectContext* context, const DevRay& ray, DevHit& out) {
    RTCRayHit rh;
    set_ray(rh.ray, ray);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene, context, &rh);
    out = to_hit(rh.ray.tfar, rh.hit.geomID, rh.hit.primID, rh.hit.u, rh.hit.v);
  }

  static void sixteen(RTCScene scene, RTCIntersectContext* context, const DevRay* rays,
                      size_t lanes, DevHit* out) {
    RTCRayHit16 rh;
    int valid[16];
    fill_packet(rh.ray, valid, rays, lanes);
    std::fill(std::begin(rh.hit.geomID), std::end(rh.hit.geomID), RTC_INVALID_GEOMETRY_ID);
    std::fill(std::begin(rh.hit.instID[0]), std::end(rh.hit.instID[0]), RTC_INVALID_GEOMETRY_ID);
    rtcIntersect16(valid, scene, context, &rh);
    for (size_t k = 0; k < lanes; ++k)
      out[k] = to_hit(rh.ray.tfar[k], rh.hit.geomID[k], rh.hit.primID[k], rh.hit.u[k], rh.hit.v[k]);
  }
};

struct OccludedQuery {
  using Result = zk_u32;

  static void one(RTCScene scene, RTCIntersectContext* context, const DevRay& ray, zk_u32& out) {
    RTCRay r;
    set_ray(r, ray);
    rtcOccluded1(scene, context, &r);
    out = to_occluded(r.tfar);
  }

  static void sixteen(RTCScene scene, RTCIntersectContext* context, const DevRay* rays,
                      size_t lanes, zk_u32* out) {
    RTCRay16 r;
    int valid[16];
    fill_packet(r, valid, rays, lanes);
    rtcOccluded16(valid, scene, context, &r);
    for (size_t k = 0; k < lanes; ++k) out[k] = to_occluded(r.tfar[k]);
  }
};

template <typename Query>
void trace_block(RTCScene scene, EmbreePacket packet, const DevRay* rays, size_t count,
                 typename Query::Result* out) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  if (packet == EmbreePacket::k1) {
    for (size_t i = 0; i < count; ++i) Query::one(scene, &context, rays[i], out[i]);
  } else {
    for (size_t i = 0; i < count; i += 16)
      Query::sixteen(scene, &context, rays + i, std::min<size_t>(16, count - i), out + i);
  }
}

template <typename Query>
double trace_all(RTCScene scene, EmbreePacket packet, const std::vector<DevRay>& rays,
                 std::vector<typename Query::Result>& out) {
  static_assert(kEmbreeBlockRays % 16 == 0, "a packet must not straddle two blocks");
  out.resize(rays.size());
  const Clock::time_point start = Clock::now();
  parallel_blocks(rays.size(), kEmbreeBlockRays, [&](size_t begin, size_t end) {
    trace_block<Query>(scene, packet, rays.data() + begin, end - begin, out.data() + begin);
  });
  return seconds_since(start);
}

}  // namespace

std::string embree_version() { return RTC_VERSION_STRING; }

// Embree reports errors through a callback, from whichever thread met them (the device's
// error code is per thread, so a query thread's error would be lost on the caller's).
struct EmbreeScene::ErrorSink {
  std::mutex mutex;
  RTCError code = RTC_ERROR_NONE;
  std::string message;

  static void report(void* user, RTCError code, const char* str) noexcept {
    ErrorSink& sink = *static_cast<ErrorSink*>(user);
    const std::lock_guard<std::mutex> lock(sink.mutex);
    if (sink.code != RTC_ERROR_NONE) return;  // keep the first
    sink.code = code;
    try {
      sink.message = str ? str : "";
    } catch (...) {  // out of memory: the code alone will have to do
    }
  }
};

void EmbreeScene::ReleaseDevice::operator()(RTCDevice d) const noexcept { rtcReleaseDevice(d); }
void EmbreeScene::ReleaseScene::operator()(RTCScene s) const noexcept { rtcReleaseScene(s); }

EmbreeScene::EmbreeScene(EmbreeScene&&) noexcept = default;
EmbreeScene& EmbreeScene::operator=(EmbreeScene&&) noexcept = default;
EmbreeScene::~EmbreeScene() = default;

void EmbreeScene::check(const char* what) const {
  RTCError code = rtcGetDeviceError(device_.get());  // also clears this thread's code
  std::string message;
  {
    const std::lock_guard<std::mutex> lock(errors_->mutex);
    if (errors_->code != RTC_ERROR_NONE) {
      code = errors_->code;
      message = std::move(errors_->message);
      errors_->code = RTC_ERROR_NONE;
      errors_->message.clear();
    }
  }
  if (code == RTC_ERROR_NONE) return;
  throw Error(std::string("Embree: ") + what + " failed: " + embree_error_name(code) +
              (message.empty() ? "" : ": " + message));
}

EmbreeScene::EmbreeScene(const Mesh& mesh)
    : errors_(std::make_unique<ErrorSink>()), triangle_count_(mesh.triangle_count()) {
  // Device and scene: Embree's defaults throughout.
  device_.reset(rtcNewDevice(nullptr));
  if (!device_)
    throw Error(std::string("Embree: rtcNewDevice failed: ") +
                embree_error_name(rtcGetDeviceError(nullptr)));
  rtcSetDeviceErrorFunction(device_.get(), &ErrorSink::report, errors_.get());
  scene_.reset(rtcNewScene(device_.get()));
  check("rtcNewScene");
  if (!scene_) throw Error("Embree: rtcNewScene returned no scene");
  rtcSetSceneBuildQuality(scene_.get(), RTC_BUILD_QUALITY_MEDIUM);
  check("rtcSetSceneBuildQuality");

  // One triangle geometry (geomID 0), so primID = index in mesh.triangles. The data is
  // copied into buffers Embree allocates: sharing ours would need the tail padding Embree's
  // 16-byte vertex loads read past the end.
  if (triangle_count_ > 0) {
    const std::string name = mesh.source.empty() ? std::string("mesh") : mesh.source;
    const size_t vertex_count = mesh.positions.size();
    if (vertex_count > std::numeric_limits<unsigned>::max() ||
        triangle_count_ > std::numeric_limits<unsigned>::max())
      throw Error("Embree: " + name + ": more than 2^32 vertices or triangles");

    std::unique_ptr<RTCGeometryTy, void (*)(RTCGeometry)> geometry(
        rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_TRIANGLE), &rtcReleaseGeometry);
    check("rtcNewGeometry");

    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geometry.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), vertex_count));
    check("rtcSetNewGeometryBuffer(vertex)");
    for (size_t i = 0; i < vertex_count; ++i) {
      vertices[3 * i + 0] = mesh.positions[i].x;
      vertices[3 * i + 1] = mesh.positions[i].y;
      vertices[3 * i + 2] = mesh.positions[i].z;
    }

    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geometry.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triangle_count_));
    check("rtcSetNewGeometryBuffer(index)");
    for (size_t i = 0; i < triangle_count_; ++i)
      for (int k = 0; k < 3; ++k) {
        const unsigned index = mesh.triangles[i][k];
        if (index >= vertex_count)
          throw Error("Embree: " + name + ": triangle " + std::to_string(i) +
                      " uses vertex " + std::to_string(index) + " of " + std::to_string(vertex_count));
        indices[3 * i + k] = index;
      }

    rtcCommitGeometry(geometry.get());
    check("rtcCommitGeometry");
    rtcAttachGeometryByID(scene_.get(), geometry.get(), 0);
    check("rtcAttachGeometryByID");
  }

  // The build: what build_ms() reports.
  const Clock::time_point start = Clock::now();
  rtcCommitScene(scene_.get());
  build_ms_ = 1e3 * seconds_since(start);
  check("rtcCommitScene");
}

double EmbreeScene::time_closest(const std::vector<DevRay>& rays, std::vector<DevHit>& out,
                                 EmbreePacket packet) const {
  const double seconds = trace_all<ClosestQuery>(scene_.get(), packet, rays, out);
  check(packet == EmbreePacket::k1 ? "rtcIntersect1" : "rtcIntersect16");
  return seconds;
}

double EmbreeScene::time_occluded(const std::vector<DevRay>& rays, std::vector<zk_u32>& out,
                                  EmbreePacket packet) const {
  const double seconds = trace_all<OccludedQuery>(scene_.get(), packet, rays, out);
  check(packet == EmbreePacket::k1 ? "rtcOccluded1" : "rtcOccluded16");
  return seconds;
}

std::vector<DevHit> EmbreeScene::closest1(const std::vector<DevRay>& rays) const {
  std::vector<DevHit> hits;
  time_closest(rays, hits, EmbreePacket::k1);
  return hits;
}

std::vector<DevHit> EmbreeScene::closest16(const std::vector<DevRay>& rays) const {
  std::vector<DevHit> hits;
  time_closest(rays, hits, EmbreePacket::k16);
  return hits;
}

std::vector<zk_u32> EmbreeScene::occluded1(const std::vector<DevRay>& rays) const {
  std::vector<zk_u32> occluded;
  time_occluded(rays, occluded, EmbreePacket::k1);
  return occluded;
}

std::vector<zk_u32> EmbreeScene::occluded16(const std::vector<DevRay>& rays) const {
  std::vector<zk_u32> occluded;
  time_occluded(rays, occluded, EmbreePacket::k16);
  return occluded;
}

}  // namespace zrak

// Embree 3 as the reference zrak is tested and benchmarked against: a zrak::Mesh in one
// Embree triangle geometry (so Embree's primID is zrak's triangle id), queried with the
// same DevRay/DevHit records as RayTracer. Built only when Embree is found (target
// zrak_embree, which defines ZRAK_HAVE_EMBREE=1); nothing else in zrak depends on it.
//
//   EmbreeScene embree(mesh);                            // RTC_BUILD_QUALITY_MEDIUM
//   std::vector<DevHit> hits = embree.closest1(rays);    // t, id (ZK_MISS), u, v
//   std::vector<zk_u32> blocked = embree.occluded16(rays);
//   double s = embree.time_closest(rays, hits, EmbreePacket::k16);  // no allocation
//
// Tunables: none on purpose. The build uses Embree's defaults (medium quality, default
// scene flags, every hardware thread through its own tasking system); queries run on one
// std::thread per hardware thread, each taking blocks of kEmbreeBlockRays rays from a shared
// counter, with denormals flushed to zero as Embree recommends. That matches zrak on PoCL,
// which also uses every core, so the two columns of `zrak bench` measure the same work.
//
// Conventions, the same as zrak's: hits in [tmin, tmax] (tnear = tmin, tfar = tmax);
// u and v are the barycentric weights of vertices 1 and 2; directions need not be unit
// length (t is in units of the direction). Degenerate triangles stay in the geometry:
// Embree never reports a hit on them, like zrak's kd-tree, which leaves them out.
#pragma once

#include <embree3/rtcore.h>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "host/scene/mesh.h"
#include "kernels/shared/zrak_shared.h"

namespace zrak {

// Rays per block a query thread takes at a time (a multiple of 16, so packets never
// straddle blocks).
constexpr size_t kEmbreeBlockRays = 4096;

// How rays are handed to Embree: one at a time (rtcIntersect1/rtcOccluded1) or in packets
// of 16 consecutive rays (rtcIntersect16/rtcOccluded16; the last packet has invalid lanes).
enum class EmbreePacket { k1 = 1, k16 = 16 };

// "3.13.5": the Embree version zrak was built against.
std::string embree_version();

// Owns an RTCDevice and an RTCScene; destructors never throw. Every Embree error becomes a
// zrak::Error naming the call, Embree's error code and its message.
class EmbreeScene {
 public:
  explicit EmbreeScene(const Mesh& mesh);
  ~EmbreeScene();
  EmbreeScene(EmbreeScene&&) noexcept;
  EmbreeScene& operator=(EmbreeScene&&) noexcept;
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;
  // A moved-from EmbreeScene may only be destroyed or assigned to.

  double build_ms() const { return build_ms_; }  // rtcCommitScene alone
  size_t triangle_count() const { return triangle_count_; }

  std::vector<DevHit> closest1(const std::vector<DevRay>& rays) const;
  std::vector<DevHit> closest16(const std::vector<DevRay>& rays) const;
  std::vector<zk_u32> occluded1(const std::vector<DevRay>& rays) const;   // 1 = occluded
  std::vector<zk_u32> occluded16(const std::vector<DevRay>& rays) const;

  // For timing: write into `out` (resized to rays.size(), which allocates nothing when it
  // already has that size) and return the seconds the queries took, threads included.
  double time_closest(const std::vector<DevRay>& rays, std::vector<DevHit>& out,
                      EmbreePacket packet) const;
  double time_occluded(const std::vector<DevRay>& rays, std::vector<zk_u32>& out,
                       EmbreePacket packet) const;

 private:
  struct ErrorSink;  // where Embree's error callback leaves the first error it reports
  struct ReleaseDevice {
    void operator()(RTCDevice d) const noexcept;
  };
  struct ReleaseScene {
    void operator()(RTCScene s) const noexcept;
  };

  // Throws zrak::Error if Embree reported an error since the last check.
  void check(const char* what) const;

  // Declared in this order so the scene goes before its device and the sink last.
  std::unique_ptr<ErrorSink> errors_;
  std::unique_ptr<RTCDeviceTy, ReleaseDevice> device_;
  std::unique_ptr<RTCSceneTy, ReleaseScene> scene_;
  size_t triangle_count_ = 0;
  double build_ms_ = 0.0;
};

}  // namespace zrak

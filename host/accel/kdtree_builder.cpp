// SAH kd-tree construction (see kdtree.h for the tunables).
//
// Each node holds references: a primitive (triangle or sphere) and its bounds clipped to the
// node ("perfect splits", Havran 2000 / Wald & Havran 2006; clip_triangle.cpp). Big nodes
// choose their split by binned SAH (O(N) per node); nodes of at most `exact_below`
// references try every exact candidate. With O(N) work per level and O(log N) levels, the
// build is O(N log N). The SAH is in kdtree_sah.h, the statistics' text in kdtree_stats.cpp.
//
// Every core takes part at every level: a node of many references bins and partitions them
// in slices on all threads (the counts are integers, so the split is the one a single
// thread finds), and below that each big enough subtree is a task of its own on a pool of
// worker threads, building into a chunk of nodes of its own. The chunks are stitched into
// the one depth-first node array at the end, so the tree is the same node for node as a
// serial build's, whatever the threads' timing.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <climits>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "host/accel/clip_triangle.h"
#include "host/accel/kd_simd.h"
#include "host/accel/kdtree.h"
#include "host/accel/kdtree_sah.h"
#include "host/core/check.h"

#if defined(__linux__)
#include <sys/mman.h>
#endif
#if defined(__SSE__)
#include <xmmintrin.h>
#endif

namespace zrak {
namespace {

using kd::BoxV;
using kd::F4;
using kd::I4;
using kd::SahEval;
using kd::splat;
using kd::TriVerts;

// 32 bytes, the box first: the binning loads min.xyz + max.x and min.z + max.xyz as two
// 4-float vectors without reading past the reference; the partition copies it as two.
struct Ref {
  Bounds3 box;    // the primitive's bounds clipped to the current node
  uint32_t prim;  // triangle id (0 … T-1) or T + sphere index
  uint32_t pad;
};

enum class Side { kBelow, kAbove };

struct Split {
  int axis = -1;
  float pos = 0.0f;
  float cost = kInfinity;
  Side planar_side = Side::kBelow;  // where primitives lying in the split plane go
};

// Sizes, in references, that decide how the work is shared (not what is built):
constexpr size_t kMinTask = 1024;          // a subtree this big may become a task of its own
constexpr size_t kParallelNode = 1 << 15;  // a node this big bins and partitions on all threads
constexpr size_t kMinSlice = 1 << 13;      // … in slices of at least this many

// --- The worker pool ------------------------------------------------------------------------

// What waits for a set of tasks: how many are still to finish, and the first exception one
// threw (rethrown by Pool::wait).
struct TaskGroup {
  size_t pending = 0;  // guarded by the pool's mutex
  std::exception_ptr error;
};

// hardware_concurrency() - 1 worker threads, the waiting thread being the last: a thread
// that waits for its tasks runs queued ones meanwhile. A task that may itself wait
// (`nests`) is only run by a worker or by the one waiting for its group; tasks that never
// wait are run by any waiting thread. Waits thus nest at most a few deep (a parallel job →
// a build → a subtree → a slice), whatever the queue holds, and no thread sits idle while
// there is a slice it could run.
class Pool {
 public:
  static Pool& instance() {
    static Pool pool;
    return pool;
  }

  unsigned threads() const { return static_cast<unsigned>(workers_.size()) + 1; }

  // Whether some thread sits idle now, waiting for work: a moment's hint (it may change
  // right after), used only to choose how to share work, never what is computed.
  bool some_idle() const { return idle_.load(std::memory_order_relaxed) > 0; }

  void submit(TaskGroup& group, std::function<void()> fn, bool nests) {
    bool waiters;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      ++group.pending;
      queue_.push_back({std::move(fn), &group, nests});
      waiters = waiting_ > 0;
    }
    wake_.notify_one();
    if (waiters) done_.notify_all();  // a waiting thread may run it
  }

  // Returns when every task of `group` has finished; rethrows the first exception one threw.
  void wait(TaskGroup& group) {
    std::unique_lock<std::mutex> lock(mutex_);
    while (group.pending > 0) {
      const auto it = std::find_if(queue_.begin(), queue_.end(),
                                   [&](const Task& t) { return t.group == &group || !t.nests; });
      if (it == queue_.end()) {
        ++waiting_;
        ++idle_;
        done_.wait(lock);
        --idle_;
        --waiting_;
        continue;
      }
      Task task = std::move(*it);
      queue_.erase(it);
      lock.unlock();
      run(task);
      lock.lock();
    }
    if (group.error) {
      std::exception_ptr e = group.error;
      group.error = nullptr;
      std::rethrow_exception(e);
    }
  }

  Pool(const Pool&) = delete;
  Pool& operator=(const Pool&) = delete;

 private:
  struct Task {
    std::function<void()> fn;
    TaskGroup* group;
    bool nests;
  };

  Pool() {
    const unsigned n = std::max(1u, std::thread::hardware_concurrency());
    for (unsigned i = 1; i < n; ++i) workers_.emplace_back([this] { work(); });
  }

  ~Pool() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : workers_) t.join();
  }

  void work() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      while (queue_.empty() && !stop_) {
        ++idle_;
        wake_.wait(lock);
        --idle_;
      }
      if (queue_.empty()) return;  // stopping
      Task task = std::move(queue_.front());
      queue_.pop_front();
      lock.unlock();
      run(task);
      lock.lock();
    }
  }

  // Runs the task, keeps its group's first exception, counts it done.
  void run(Task& task) {
    std::exception_ptr error;
    try {
      task.fn();
    } catch (...) {
      error = std::current_exception();
    }
    task.fn = nullptr;  // what it captured goes before its group is told
    const std::lock_guard<std::mutex> lock(mutex_);
    if (error && !task.group->error) task.group->error = error;
    if (--task.group->pending == 0) done_.notify_all();
  }

  std::mutex mutex_;
  std::condition_variable wake_;  // workers: a task arrived, or stop
  std::condition_variable done_;  // waiting threads: a group finished, or a task arrived
  std::deque<Task> queue_;
  std::vector<std::thread> workers_;
  size_t waiting_ = 0;
  std::atomic<int> idle_{0};  // threads blocked for want of work (changed under the mutex)
  bool stop_ = false;
};

// Runs body(0) … body(count-1) on the pool, the caller running body(0) and whatever else is
// queued; returns when all are done (rethrowing the first exception). The bodies never wait.
template <typename Body>
void for_slices(size_t count, const Body& body) {
  Pool& pool = Pool::instance();
  TaskGroup group;
  for (size_t s = 1; s < count; ++s) pool.submit(group, [&body, s] { body(s); }, false);
  std::exception_ptr error;
  try {
    body(0);
  } catch (...) {
    error = std::current_exception();
  }
  pool.wait(group);  // the other slices use the caller's data: wait for them even so
  if (error) std::rethrow_exception(error);
}

// --- Reference memory -----------------------------------------------------------------------

// Memory in blocks of 2^k bytes (64 KiB and up), kept between uses: a fresh page costs a
// fault and the kernel zeroing it, more than the partition that fills it, and a build
// takes and gives back many blocks (a subtree task's references, the root's). Blocks of
// 2 MiB and up are aligned to 2 MiB and marked for transparent huge pages: one fault per
// 2 MiB where the system allows it. build_kdtree trims what the cache holds when it ends.
class BlockCache {
 public:
  // Never destroyed: threads' arenas give their blocks back as the threads end, which may
  // be after static objects are gone.
  static BlockCache& instance() {
    static BlockCache* const cache = new BlockCache;
    return *cache;
  }

  // A block of at least `bytes`; its size in *size.
  void* take(size_t bytes, size_t* size) {
    int k = kMinShift;
    while ((size_t(1) << k) < bytes) ++k;
    *size = size_t(1) << k;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      std::vector<void*>& free = free_[k];
      if (!free.empty()) {
        void* const p = free.back();
        free.pop_back();
        cached_ -= *size;
        return p;
      }
    }
    void* p = nullptr;
    if (*size >= kHuge) {
      p = std::aligned_alloc(kHuge, *size);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
      if (p) madvise(p, *size, MADV_HUGEPAGE);  // a hint: without it, small pages
#endif
    } else {
      p = std::malloc(*size);
    }
    if (!p) throw std::bad_alloc();
    return p;
  }

  void give(void* p, size_t size) {
    int k = kMinShift;
    while ((size_t(1) << k) < size) ++k;
    const std::lock_guard<std::mutex> lock(mutex_);
    free_[k].push_back(p);
    cached_ += size;
  }

  // Frees cached blocks, the biggest first, until at most `keep` bytes are cached.
  void trim(size_t keep) {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (int k = kMaxShift; k >= kMinShift && cached_ > keep; --k)
      while (!free_[k].empty() && cached_ > keep) {
        std::free(free_[k].back());
        free_[k].pop_back();
        cached_ -= size_t(1) << k;
      }
  }

 private:
  static constexpr int kMinShift = 16, kMaxShift = 47;
  static constexpr size_t kHuge = size_t(1) << 21;
  BlockCache() = default;
  std::mutex mutex_;
  std::vector<void*> free_[kMaxShift + 1];
  size_t cached_ = 0;  // bytes
};

// What the cache keeps between builds: 64 MiB, a few builds of a few hundred thousand
// triangles' worth (the benchmark's and the renderer's sub-scenes then touch no new pages).
constexpr size_t kCacheKeep = size_t(64) << 20;

// An array of T from the block cache, given back when it goes. Raw memory: the partition
// writes whole references into it, nothing is constructed first.
template <typename T>
class CachedArray {
 public:
  CachedArray() = default;
  explicit CachedArray(size_t n) { p_ = BlockCache::instance().take(std::max<size_t>(n, 1) * sizeof(T), &bytes_); }
  CachedArray(CachedArray&& o) noexcept : p_(o.p_), bytes_(o.bytes_) { o.p_ = nullptr; }
  CachedArray& operator=(CachedArray&& o) noexcept {
    if (this != &o) {
      reset();
      p_ = o.p_;
      bytes_ = o.bytes_;
      o.p_ = nullptr;
    }
    return *this;
  }
  ~CachedArray() { reset(); }
  T* get() const { return static_cast<T*>(p_); }
  size_t capacity() const { return bytes_ / sizeof(T); }
  void reset() {
    if (p_) BlockCache::instance().give(p_, bytes_);
    p_ = nullptr;
  }

 private:
  void* p_ = nullptr;
  size_t bytes_ = 0;
};
using RefArray = CachedArray<Ref>;

// A thread's stack of reference arrays: a node's children take their arrays from it and
// give them back when both subtrees are built (last in, first out, however tasks nest on
// the thread). Its blocks stay from node to node and build to build, so the pages are
// touched once; build_kdtree trims what a huge build left.
class Arena {
 public:
  struct Mark {
    size_t top, used;
  };

  static Arena& of_this_thread() {
    thread_local Arena arena;
    return arena;
  }

  Mark mark() const { return {top_, used_}; }
  void release(const Mark& m) {
    top_ = m.top;
    used_ = m.used;
  }

  Ref* alloc(size_t n) {
    n = std::max<size_t>(n, 1);
    if (top_ == 0 || used_ + n > blocks_[top_ - 1].capacity()) {
      if (top_ < blocks_.size() && blocks_[top_].capacity() < n) blocks_.resize(top_);  // too small: replaced
      if (top_ == blocks_.size()) {
        const size_t last = blocks_.empty() ? 0 : blocks_.back().capacity();
        blocks_.emplace_back(std::max({n, kMinBlock, last}));
      }
      ++top_;
      used_ = 0;
    }
    Ref* const p = blocks_[top_ - 1].get() + used_;
    used_ += n;
    return p;
  }

  // Frees the unused blocks beyond the first `keep` references' worth.
  void trim(size_t keep) {
    size_t kept = 0, i = 0;
    for (; i < blocks_.size() && (i < top_ || kept + blocks_[i].capacity() <= keep); ++i) kept += blocks_[i].capacity();
    blocks_.resize(i);
  }

 private:
  static constexpr size_t kMinBlock = size_t(1) << 16;  // 2 MiB
  std::vector<RefArray> blocks_;
  size_t top_ = 0, used_ = 0;  // blocks in use; references used in the last of them
};

// What a thread keeps between builds (32 MiB): a build of a few hundred thousand triangles
// then touches no new pages, and a huge one does not hold its memory after.
constexpr size_t kArenaKeep = size_t(1) << 20;  // references (32 MiB)

// --- Chunks of the tree ---------------------------------------------------------------------

// What one build task produces: a depth-first node array with local indices and its leaf
// lists, the numbers the statistics are summed from, and the chunks of the subtrees it
// handed to other tasks, each standing in for one placeholder node.
struct Chunk {
  std::vector<DevKdNode> nodes;
  std::vector<zk_u32> leaf_primitives;
  struct Subtree {
    zk_u32 at;  // the placeholder node
    std::unique_ptr<Chunk> chunk;
  };
  std::vector<Subtree> subtrees;
  RefArray input;  // a subtree task's references, until it has been built
  size_t leaves = 0, empty_leaves = 0;
  int depth = 0;
  double sah_area_cost = 0.0;  // Σ cost × surface area, divided by the root's area at the end
  // Filled by count_totals: this chunk's nodes and leaf entries with its subtrees'.
  size_t total_nodes = 0, total_entries = 0;

  // Room for the subtree of n references, as trees usually come out (two nodes and three
  // leaf entries per reference or fewer), so that the arrays are seldom copied as they
  // grow; the pages are only touched as they fill.
  void reserve_for(size_t n) {
    nodes.reserve(2 * n);
    leaf_primitives.reserve(3 * n);
  }
};

// Sorts each chunk's subtrees into node order, sums sizes and statistics over the subtrees.
void count_totals(Chunk& c) {
  std::sort(c.subtrees.begin(), c.subtrees.end(),
            [](const Chunk::Subtree& a, const Chunk::Subtree& b) { return a.at < b.at; });
  c.total_nodes = c.nodes.size() - c.subtrees.size();
  c.total_entries = c.leaf_primitives.size();
  for (Chunk::Subtree& s : c.subtrees) {
    count_totals(*s.chunk);
    c.total_nodes += s.chunk->total_nodes;
    c.total_entries += s.chunk->total_entries;
  }
}

// Writes chunk c into the final arrays, its first node at `node_base` and its first leaf
// entry at `entry_base`: the depth-first order a serial build gives, each placeholder
// replaced by its subtree. With a group, each subtree is written by a task of its own.
void write_chunk(const Chunk& c, DevKdNode* nodes, zk_u32* entries, size_t node_base, size_t entry_base,
                 TaskGroup* group) {
  // Where each local node lands (a placeholder: where its subtree's root does).
  std::vector<zk_u32> global(c.nodes.size());
  size_t node = node_base, s = 0;
  for (size_t i = 0; i < c.nodes.size(); ++i) {
    global[i] = static_cast<zk_u32>(node);
    const bool placeholder = s < c.subtrees.size() && c.subtrees[s].at == i;
    node += placeholder ? c.subtrees[s++].chunk->total_nodes : 1;
  }
  // The nodes in order, the leaf entries following them.
  size_t entry = entry_base;
  s = 0;
  for (size_t i = 0; i < c.nodes.size(); ++i) {
    if (s < c.subtrees.size() && c.subtrees[s].at == i) {
      const Chunk& sub = *c.subtrees[s++].chunk;
      const size_t at = global[i], first_entry = entry;
      if (group)
        Pool::instance().submit(
            *group,
            [&sub, nodes, entries, at, first_entry, group] { write_chunk(sub, nodes, entries, at, first_entry, group); },
            false);
      else
        write_chunk(sub, nodes, entries, at, first_entry, nullptr);
      entry += sub.total_entries;
      continue;
    }
    const DevKdNode n = c.nodes[i];
    if (zk_node_is_leaf(n)) {
      const zk_u32 offset = zk_node_prim_offset(n), count = zk_node_prim_count(n);
      std::copy(c.leaf_primitives.begin() + offset, c.leaf_primitives.begin() + offset + count, entries + entry);
      nodes[global[i]] = zk_make_leaf(static_cast<zk_u32>(entry), count);
      entry += count;
    } else {
      nodes[global[i]] = zk_make_interior(zk_node_axis(n), zk_node_split(n), global[zk_node_above_child(n)]);
    }
  }
}

// Per-bin counts of the references that start (lower face) and end (upper face) in each bin,
// x, y, z starts then x, y, z ends. Counts are integers: summing the counts of slices of a
// node in any order gives the same numbers, so a node binned on many threads gets the same
// split as one binned on one.
struct BinCounts {
  static constexpr int kMaxBins = 64;
  uint32_t c[6][kMaxBins];

  void clear(int nbins) {
    // Whole F4s (the rows have room): a loop the compiler keeps inline, no memset calls.
    const I4 zero = {0, 0, 0, 0};
    for (int k = 0; k < 6; ++k)
      for (int i = 0; i < nbins; i += 4) std::memcpy(&c[k][i], &zero, sizeof zero);
  }
  void add(const BinCounts& o, int nbins) {
    for (int k = 0; k < 6; ++k)
      for (int i = 0; i < nbins; ++i) c[k][i] += o.c[k][i];
  }
};

// The bins of one node (binned SAH): `nbins` per axis, plane i (0 … nbins) of axis a at
// min + extent · i / nbins, computed once here and used both to bin and to price a split.
struct Binning {
  static constexpr int kMaxBins = BinCounts::kMaxBins;
  static constexpr int kPlaneStride = kMaxBins + 8;  // planes 0 … nbins + 4: whole F4s
  int nbins;
  // Lanes: start x, y, z, end x from min.xyz + max.x; start z, end x, y, z from min.z +
  // max.xyz.
  F4 off0, off1, sc0, sc1;
  alignas(16) float plane_at[3][kPlaneStride];

  Binning(const Bounds3& box, int bins) : nbins(std::clamp(bins, 4, kMaxBins)) {
    float scale[3];
    for (int a = 0; a < 3; ++a) {
      const float extent = box.max[a] - box.min[a];
      scale[a] = extent > 0.0f ? static_cast<float>(nbins) / extent : 0.0f;
      // (A subnormal extent would make the scale infinite and the bins of its faces NaN:
      // such an axis is priced with every reference in bin 0, wrong but harmless.)
      if (!std::isfinite(scale[a])) scale[a] = 0.0f;
    }
    off0 = F4{box.min.x, box.min.y, box.min.z, box.min.x};
    off1 = F4{box.min.z, box.min.x, box.min.y, box.min.z};
    sc0 = F4{scale[0], scale[1], scale[2], scale[0]};
    sc1 = F4{scale[2], scale[0], scale[1], scale[2]};
    // Four planes at a time, each exactly min + extent · i / nbins as a float computes it.
    // (Dividing by a power of two is multiplying by its inverse, exactly: the default 16
    // bins take the multiply.)
    const F4 fbins = splat(static_cast<float>(nbins)), four = splat(4.0f);
    const bool power_of_two = (nbins & (nbins - 1)) == 0;
    const F4 inverse = splat(1.0f / static_cast<float>(nbins));
    for (int a = 0; a < 3; ++a) {
      const F4 lo = splat(box.min[a]), extent = splat(box.max[a] - box.min[a]);
      F4 fi = {0.0f, 1.0f, 2.0f, 3.0f};  // small integers: adding 4 is exact
      for (int i = 0; i <= nbins + 4; i += 4, fi += four) {
        const F4 p = power_of_two ? lo + extent * fi * inverse : lo + extent * fi / fbins;
        std::memcpy(&plane_at[a][i], &p, sizeof p);
      }
    }
  }

  // Adds refs[0 … n-1] to `counts`.
  //
  // A reference's bins come from its faces scaled to bin units, clamped in float, so that
  // rounding at the node's faces stays in range (the coordinates are finite). Rounding in
  // the scaled coordinate can put a face that lies on (or within an ulp of) a plane into the
  // bin on the wrong side of it; those few references are corrected against the planes
  // themselves, so that the counts are exact: a reference counts below plane i when its
  // lower face is below it (or it lies in the plane: the partition sends those below), above
  // when its upper face is above it. A face on a plane is common: the planes of a symmetric
  // model's box halve it where its mirror plane is, and the faces of axis-aligned geometry
  // meet the planes of its bounds.
  void count(const Ref* refs, size_t n, BinCounts& counts) const {
    const F4 zero = splat(0.0f), top = splat(static_cast<float>(nbins - 1)), eps = splat(1e-3f);
    // A lane's bin is its scaled coordinate truncated, clamped to 0 … nbins-1. Where the
    // coordinate ± 1e-3 of a bin (far more than rounding) truncates to the same bin, no
    // inner plane lies that near and the bin is right; a face on the node's own faces, as
    // every clipped reference has, clamps to the same bin too. Most references take their
    // bins so; the few near a plane are corrected (count_exact).
    const auto bin_of = [&](F4 u) { return __builtin_convertvector(kd::min(kd::max(u, zero), top), I4); };
    uint32_t(&c)[6][kMaxBins] = counts.c;
    size_t k = 0;
#if defined(__SSE__)
    // Four references at a time, one per lane: their boxes transposed to six vectors (min x,
    // y, z, max x, y, z), each binned on its own axis with the same arithmetic as one
    // reference's lanes below.
    const F4 lo[3] = {splat(off0[0]), splat(off0[1]), splat(off0[2])};
    const F4 sc[3] = {splat(sc0[0]), splat(sc0[1]), splat(sc0[2])};
    for (; k + 4 <= n; k += 4) {
      F4 a[4], b[4];  // min.xyz + max.x; max.yz + the primitive and padding (moved, unused)
      for (int j = 0; j < 4; ++j) {
        std::memcpy(&a[j], &refs[k + j].box.min.x, sizeof a[j]);
        std::memcpy(&b[j], &refs[k + j].box.max.y, sizeof b[j]);
      }
      const F4 t0 = _mm_unpacklo_ps(a[0], a[1]), t1 = _mm_unpacklo_ps(a[2], a[3]);
      const F4 t2 = _mm_unpackhi_ps(a[0], a[1]), t3 = _mm_unpackhi_ps(a[2], a[3]);
      const F4 s0 = _mm_unpacklo_ps(b[0], b[1]), s1 = _mm_unpacklo_ps(b[2], b[3]);
      const F4 faces[6] = {_mm_movelh_ps(t0, t1), _mm_movehl_ps(t1, t0), _mm_movelh_ps(t2, t3),
                           _mm_movehl_ps(t3, t2), _mm_movelh_ps(s0, s1), _mm_movehl_ps(s1, s0)};
      alignas(16) int32_t bin[6][4];
      I4 same = {-1, -1, -1, -1};
      for (int f = 0; f < 6; ++f) {
        const int axis = f % 3;
        const F4 u = (faces[f] - lo[axis]) * sc[axis];
        // No clamp below: u ≥ 0 (the faces lie in the node) and u - 1e-3 truncates toward
        // zero; u ≤ nbins + rounding, so u - 1e-3 truncates below nbins.
        const I4 low = __builtin_convertvector(u - eps, I4);
        same &= low == __builtin_convertvector(kd::min(u + eps, top), I4);
        std::memcpy(bin[f], &low, sizeof low);
      }
      const int near_lanes = ~_mm_movemask_ps(reinterpret_cast<F4>(same)) & 15;
      for (int j = 0; j < 4; ++j) {
        if (near_lanes & (1 << j)) {
          count_exact(&refs[k + j].box.min.x, counts);
          continue;
        }
        ++c[0][bin[0][j]], ++c[1][bin[1][j]], ++c[2][bin[2][j]];
        ++c[3][bin[3][j]], ++c[4][bin[4][j]], ++c[5][bin[5][j]];
      }
    }
#endif
    for (; k < n; ++k) {
      const float* p = &refs[k].box.min.x;
      F4 v0, v1;
      std::memcpy(&v0, p, sizeof v0);
      std::memcpy(&v1, p + 2, sizeof v1);
      const F4 u0 = (v0 - off0) * sc0, u1 = (v1 - off1) * sc1;  // in bins; plane i at i
      const I4 b0 = bin_of(u0 - eps), b1 = bin_of(u1 - eps);
      if (kd::any((b0 != bin_of(u0 + eps)) | (b1 != bin_of(u1 + eps)))) {
        count_exact(p, counts);
        continue;
      }
      ++c[0][b0[0]], ++c[1][b0[1]], ++c[2][b0[2]];
      ++c[3][b1[1]], ++c[4][b1[2]], ++c[5][b1[3]];
    }
  }

  // The reference with box p (min.xyz, max.xyz) near a plane: its bins from the
  // coordinates truncated, then moved to the side of the planes its faces are on.
  void count_exact(const float* p, BinCounts& counts) const {
    const F4 zero = splat(0.0f), top = splat(static_cast<float>(nbins - 1));
    const auto bin_of = [&](F4 u) { return __builtin_convertvector(kd::min(kd::max(u, zero), top), I4); };
    F4 v0, v1;
    std::memcpy(&v0, p, sizeof v0);
    std::memcpy(&v1, p + 2, sizeof v1);
    const I4 t0 = bin_of((v0 - off0) * sc0), t1 = bin_of((v1 - off1) * sc1);
    const int first[3] = {t0[0], t0[1], t0[2]}, end[3] = {t1[1], t1[2], t1[3]};
    const int last = nbins - 1;
    for (int a = 0; a < 3; ++a) {
      const float lo = p[a], hi = p[3 + a];
      const float* const plane = plane_at[a];
      int s = first[a], e = end[a];
      if (lo == hi) {  // in a plane: below it
        while (s > 0 && lo <= plane[s]) --s;
        while (s < last && lo > plane[s + 1]) ++s;
      } else {
        while (s > 0 && lo < plane[s]) --s;
        while (s < last && lo >= plane[s + 1]) ++s;
      }
      while (e > 0 && hi <= plane[e]) --e;
      while (e < last && hi > plane[e + 1]) ++e;
      ++counts.c[a][s];
      ++counts.c[3 + a][e];
    }
  }

  // The cheapest bin plane for a node of n references with these counts (axis -1: none).
  // The SAH of the planes four at a time, a plane per lane. The counts fit the int lanes:
  // build_kdtree refuses more than INT_MAX references, and a node holds at most as many
  // references as its parent (clipping adds references to the tree, never to a node).
  Split best_split(const Bounds3& box, const KdBuildOptions& opt, const BinCounts& counts, size_t n) const {
    constexpr int kMaxPlanes = (kMaxBins + 3) / 4 * 4;
    const SahEval sah(box, opt);
    const int planes = nbins - 1;
    Split best;
    for (int axis = 0; axis < 3; ++axis) {
      const float extent = box.max[axis] - box.min[axis];
      if (!(extent > 0.0f)) continue;
      // Plane i lies between bins i-1 and i: a reference whose start bin is below i has
      // a part below the plane; one whose end bin is at or above i, a part above.
      // The counts below and above the planes are prefix sums of the bins, four planes at
      // a time (the lanes past the last plane are priced too, then left out).
      alignas(16) float costs[kMaxPlanes];
      F4 cheapest4 = splat(kInfinity);
      const I4 zi = {0, 0, 0, 0}, lanes = {0, 1, 2, 3};
      I4 below_before = zi, ends_before = zi;  // in every lane: the sums over earlier groups
      const I4 all = zi + static_cast<int>(n);
      for (int i = 0; i < planes; i += 4) {
        I4 starts, ends;
        std::memcpy(&starts, &counts.c[axis][i], sizeof starts);
        std::memcpy(&ends, &counts.c[3 + axis][i], sizeof ends);
        const I4 nbi = below_before + kd::prefix_sum(starts);
        const I4 ended = ends_before + kd::prefix_sum(ends);
        below_before = kd::broadcast_last(nbi);
        ends_before = kd::broadcast_last(ended);
        const I4 nai = all - ended;
        F4 pos, pb, pa;
        std::memcpy(&pos, &plane_at[axis][i + 1], sizeof pos);
        sah.child_probabilities(axis, pos, pb, pa);
        const F4 fnb = __builtin_convertvector(nbi, F4), fna = __builtin_convertvector(nai, F4);
        const F4 cost = sah.cost(pb, pa, fnb, fna, (nbi == zi) | (nai == zi));
        const F4 priced = lanes + i < planes ? cost : splat(kInfinity);  // no plane: no price
        std::memcpy(costs + i, &priced, sizeof priced);
        cheapest4 = kd::min(cheapest4, priced);
      }
      // The first cheapest plane (axis by axis, plane by plane, as a scan with `<` would
      // find it): the cheapest cost over the lanes, then the first plane that has it.
      const float cheapest = std::min(std::min(cheapest4[0], cheapest4[1]), std::min(cheapest4[2], cheapest4[3]));
      if (cheapest < best.cost) {
        int at = 0;
        for (;; at += 4) {
          F4 c4;
          std::memcpy(&c4, costs + at, sizeof c4);
          const int equal = kd::mask_bits(c4 == splat(cheapest));
          if (equal != 0) {
            at += __builtin_ctz(static_cast<unsigned>(equal));
            break;
          }
        }
        best = {axis, plane_at[axis][at + 1], cheapest, Side::kBelow};
      }
    }
    return best;
  }
};

class Builder {
 public:
  Builder(const Mesh& mesh, const TriVerts* tris, const std::vector<Sphere3>& spheres, const KdBuildOptions& options,
          int max_depth, bool parallel, float clip_margin, TaskGroup* tasks)
      : mesh_(mesh),
        tris_(tris),
        spheres_(spheres),
        opt_(options),
        max_depth_(max_depth),
        parallel_(parallel),
        clip_margin_(clip_margin),
        tasks_(tasks) {}

  // Builds the subtree over refs[0 … n-1] (which stay untouched) into `out`.
  void build(Chunk& out, const Bounds3& box, const Ref* refs, size_t n, int depth, int bad_refines) const {
    const float area = box.surface_area();
    const float leaf_cost = opt_.intersect_cost * static_cast<float>(n);

    // Choose the split, or decide this node is a leaf.
    Split split;
    if (n > 1 && depth < max_depth_ && area > 0.0f)
      split = n > static_cast<size_t>(opt_.exact_below) ? find_binned(box, refs, n) : find_exact(box, refs, n);
    if (split.axis >= 0 && split.cost > leaf_cost) ++bad_refines;
    if (split.axis < 0 || (split.cost > 4.0f * leaf_cost && n < 16) || bad_refines >= 3) {
      make_leaf(out, box, refs, n, depth);
      return;
    }

    // Partition the references, clipping those that straddle the plane to each child. The
    // children's arrays come from this thread's arena; the one above from the heap where it
    // may become a task of its own (a task outlives this call).
    const int axis = split.axis;
    const float pos = split.pos;
    Bounds3 below_box = box, above_box = box;
    below_box.max[axis] = pos;
    above_box.min[axis] = pos;
    Arena& arena = Arena::of_this_thread();
    const Arena::Mark mark = arena.mark();
    const bool may_spawn = tasks_ != nullptr && n >= kMinTask;
    Ref* const below = arena.alloc(n);
    RefArray above_heap = may_spawn ? RefArray(n) : RefArray();
    Ref* const above = may_spawn ? above_heap.get() : arena.alloc(n);
    const Cut cut{axis, pos, split.planar_side == Side::kBelow, below_box, above_box};
    size_t nb, na;
    if (in_slices(n))
      partition_parallel(cut, refs, n, below, above, nb, na);
    else
      partition(cut, refs, n, below, above, nb, na);

    // Emit this node, then the subtree below (next in the array), then the one above.
    const size_t self = out.nodes.size();
    out.nodes.push_back({});
    out.sah_area_cost += opt_.traversal_cost * area;
    if (may_spawn && na >= kMinTask) {
      // The subtree above becomes a task building into a chunk of its own, which stands
      // in for a placeholder node after the subtree below. (The chunk is ours from the
      // start: should the subtree below throw, it outlives the task.)
      out.subtrees.push_back({0, std::make_unique<Chunk>()});
      const size_t slot = out.subtrees.size() - 1;
      Chunk* const chunk = out.subtrees[slot].chunk.get();
      chunk->input = std::move(above_heap);
      chunk->reserve_for(na);
      Pool::instance().submit(
          *tasks_,
          [this, chunk, above_box, na, depth, bad_refines] {
            build(*chunk, above_box, chunk->input.get(), na, depth + 1, bad_refines);
            chunk->input.reset();
            Arena::of_this_thread().trim(kArenaKeep);
          },
          true);
      build(out, below_box, below, nb, depth + 1, bad_refines);
      const zk_u32 at = static_cast<zk_u32>(out.nodes.size());
      out.nodes[self] = zk_make_interior(axis, pos, at);
      out.nodes.push_back({});  // the placeholder
      out.subtrees[slot].at = at;
    } else {
      build(out, below_box, below, nb, depth + 1, bad_refines);
      out.nodes[self] = zk_make_interior(axis, pos, static_cast<zk_u32>(out.nodes.size()));
      build(out, above_box, above, na, depth + 1, bad_refines);
    }
    arena.release(mark);
  }

 private:
  // Whether a node of n references bins and partitions in slices on all threads: a big
  // one, while some thread has nothing else to do (near the root; deeper down every thread
  // has subtrees of its own, and the slices would only cost the extra pass). Either way
  // the node gets the same split and the same children.
  bool in_slices(size_t n) const { return parallel_ && n >= kParallelNode && Pool::instance().some_idle(); }

  // A split as the partition applies it.
  struct Cut {
    int axis;
    float pos;
    bool planar_below;  // references lying in the plane go below
    Bounds3 below_box, above_box;
  };

  // Where a reference goes: below, above, or neither (it straddles the plane: clipped to
  // both). One lying in the plane (lo == hi == pos) goes to the planar side.
  static void classify(const Cut& cut, const Ref& r, bool& to_below, bool& to_above) {
    const float* const b = &r.box.min.x;  // min.xyz, max.xyz (a glm index would branch)
    const float lo = b[cut.axis], hi = b[3 + cut.axis];
    to_below = hi <= cut.pos && (lo < cut.pos || cut.planar_below);
    to_above = lo >= cut.pos && !to_below;
  }

  // Branches, not flags: the sides come in runs (neighbouring triangles lie together), so
  // they predict well, and a store whose address waits on the last comparison is slower.
  //
  // A straddling reference keeps a slot on each side and is clipped a few straddling
  // references later, in a batch whose triangles were fetched meanwhile: they are read by
  // id, scattered over a big mesh, and clipping would otherwise wait for memory. A side
  // the clipped reference misses (rare) leaves a hole, closed at the end.
  void partition(const Cut& cut, const Ref* refs, size_t n, Ref* below, Ref* above, size_t& nb_out,
                 size_t& na_out) const {
    size_t nb = 0, na = 0;
    const int axis = cut.axis;  // (kept in registers: the stores below might alias `cut`)
    const float pos = cut.pos;
    const bool planar_below = cut.planar_below;
    constexpr int kBatch = 8;
    struct Straddler {
      size_t ref, below, above;  // its index and its slots
    } batch[kBatch];
    int pending = 0;
    bool holes = false;
    const auto clip_batch = [&] {
      for (int k = 0; k < pending; ++k) {
        const Straddler& s = batch[k];
        const Ref& r = refs[s.ref];
        Bounds3 bb, ab;
        clip_reference(r, axis, pos, cut.below_box, cut.above_box, bb, ab);
        below[s.below] = {bb, bb.empty() ? kHole : r.prim, 0};
        above[s.above] = {ab, ab.empty() ? kHole : r.prim, 0};
        holes |= bb.empty() | ab.empty();
      }
      pending = 0;
    };
    for (size_t i = 0; i < n; ++i) {
      const Ref& r = refs[i];
      const float* const b = &r.box.min.x;
      const float lo = b[axis], hi = b[3 + axis];
      if (hi <= pos && (lo < pos || planar_below)) {
        below[nb++] = r;
      } else if (lo >= pos) {
        above[na++] = r;
      } else {
        if (r.prim < triangle_count_) __builtin_prefetch(&tris_[r.prim]);
        batch[pending++] = {i, nb++, na++};
        if (pending == kBatch) clip_batch();
      }
    }
    clip_batch();
    if (holes) {
      nb = std::remove_if(below, below + nb, [](const Ref& r) { return r.prim == kHole; }) - below;
      na = std::remove_if(above, above + na, [](const Ref& r) { return r.prim == kHole; }) - above;
    }
    nb_out = nb;
    na_out = na;
  }

  static constexpr uint32_t kHole = 0xFFFFFFFFu;  // no primitive: ids stay below INT_MAX

  // The partition of a big node in slices on all threads, in the order partition() keeps:
  // each slice first counts what it sends each way (clipping its straddling references
  // once, keeping their parts), then writes from where the slices before it end.
  void partition_parallel(const Cut& cut, const Ref* refs, size_t n, Ref* below, Ref* above, size_t& nb_out,
                          size_t& na_out) const {
    const size_t slices = std::min<size_t>(4 * Pool::instance().threads(), n / kMinSlice);
    struct Slice {
      size_t begin, end, nb = 0, na = 0;
      std::vector<Bounds3> parts;  // below, above for each straddling reference, in order
    };
    std::vector<Slice> slice(slices);
    for (size_t s = 0; s < slices; ++s) {
      slice[s].begin = n * s / slices;
      slice[s].end = n * (s + 1) / slices;
    }
    for_slices(slices, [&](size_t s) {
      Slice& sl = slice[s];
      for (size_t i = sl.begin; i < sl.end; ++i) {
        bool to_below, to_above;
        classify(cut, refs[i], to_below, to_above);
        if (to_below | to_above) {
          sl.nb += to_below;
          sl.na += to_above;
          continue;
        }
        Bounds3 bb, ab;
        clip_reference(refs[i], cut.axis, cut.pos, cut.below_box, cut.above_box, bb, ab);
        sl.nb += !bb.empty();
        sl.na += !ab.empty();
        sl.parts.push_back(bb);
        sl.parts.push_back(ab);
      }
    });
    size_t nb = 0, na = 0;
    std::vector<size_t> first_below(slices), first_above(slices);
    for (size_t s = 0; s < slices; ++s) {
      first_below[s] = nb;
      first_above[s] = na;
      nb += slice[s].nb;
      na += slice[s].na;
    }
    for_slices(slices, [&](size_t s) {
      const Slice& sl = slice[s];
      Ref* b = below + first_below[s];
      Ref* a = above + first_above[s];
      const Bounds3* part = sl.parts.data();
      for (size_t i = sl.begin; i < sl.end; ++i) {
        const Ref& r = refs[i];
        bool to_below, to_above;
        classify(cut, r, to_below, to_above);
        if (to_below) {
          *b++ = r;
        } else if (to_above) {
          *a++ = r;
        } else {
          if (!part[0].empty()) *b++ = {part[0], r.prim, 0};
          if (!part[1].empty()) *a++ = {part[1], r.prim, 0};
          part += 2;
        }
      }
    });
    nb_out = nb;
    na_out = na;
  }

  Split find_binned(const Bounds3& box, const Ref* refs, size_t n) const {
    const Binning bins(box, opt_.bins);
    BinCounts counts;
    counts.clear(bins.nbins);
    if (in_slices(n)) {
      // Slices binned on all threads, their counts summed: integers, the same in any order.
      const size_t slices = std::min<size_t>(4 * Pool::instance().threads(), n / kMinSlice);
      std::vector<BinCounts> part(slices);
      for_slices(slices, [&](size_t s) {
        part[s].clear(bins.nbins);
        const size_t begin = n * s / slices, end = n * (s + 1) / slices;
        bins.count(refs + begin, end - begin, part[s]);
      });
      for (const BinCounts& p : part) counts.add(p, bins.nbins);
    } else {
      bins.count(refs, n, counts);
    }
    return bins.best_split(box, opt_, counts, n);
  }

  // Every exact candidate: each face of a reference inside the node. At a candidate, the
  // references below are those whose lower face is below it, those above are those whose
  // upper face is above it, and those lying in it go to the cheaper side.
  Split find_exact(const Bounds3& box, const Ref* refs, size_t n) const {
    return n <= kSmallExact ? find_exact_small(box, refs, n) : find_exact_sweep(box, refs, n);
  }

  // A small node (the usual exact one) counts each candidate against each reference, four
  // candidates at a time: no sort, no branches, the same counts and costs as the sweep
  // below. The cheapest candidate wins; among equally cheap ones the lowest axis, then the
  // lowest position, as the sweep finds them.
  static constexpr size_t kSmallExact = 16;
  Split find_exact_small(const Bounds3& box, const Ref* refs, size_t n) const {
    const SahEval sah(box, opt_);
    Split best;
    F4 lo[kSmallExact], hi[kSmallExact];
    alignas(16) float cand[2 * kSmallExact + 4];
    for (int axis = 0; axis < 3; ++axis) {
      const float box_lo = box.min[axis], box_hi = box.max[axis];
      if (!(box_hi > box_lo)) continue;
      size_t m = 0;
      bool any_planar = false;
      for (size_t k = 0; k < n; ++k) {
        const float* const b = &refs[k].box.min.x;
        const float l = b[axis], h = b[3 + axis];
        lo[k] = splat(l);
        hi[k] = splat(h);
        cand[m] = l + 0.0f;  // -0 → +0: the same plane
        m += (l > box_lo) & (l < box_hi);
        cand[m] = h + 0.0f;
        m += (h != l) & (h > box_lo) & (h < box_hi);
        any_planar |= h == l;
      }
      if (m == 0) continue;
      for (size_t i = m; i % 4 != 0; ++i) cand[i] = cand[m - 1];  // repeats: the same cost
      // Per lane the cheapest candidate so far (then the lowest), and its side.
      F4 best_cost = splat(kInfinity), best_pos = splat(0.0f);
      I4 best_below = {0, 0, 0, 0};
      const I4 zi = {0, 0, 0, 0};
      // Without references lying in a plane (most axes of most nodes) the two sides cost
      // the same and there is nothing to count for them.
      if (any_planar) {
        for (size_t i = 0; i < m; i += 4) {
          F4 p;
          std::memcpy(&p, cand + i, sizeof p);
          I4 nb = zi, na = zi, planar = zi;  // masks are -1: subtracting counts
          for (size_t k = 0; k < n; ++k) {
            nb -= lo[k] < p;
            na -= hi[k] > p;
            planar -= (lo[k] == p) & (hi[k] == p);
          }
          F4 pb, pa;
          sah.child_probabilities(axis, p, pb, pa);
          const I4 nb1 = nb + planar, na2 = na + planar;
          const F4 below = sah.cost(pb, pa, __builtin_convertvector(nb1, F4), __builtin_convertvector(na, F4),
                                    (nb1 == zi) | (na == zi));
          const F4 above = sah.cost(pb, pa, __builtin_convertvector(nb, F4), __builtin_convertvector(na2, F4),
                                    (nb == zi) | (na2 == zi));
          const F4 cost = kd::min(below, above);  // std::min(below, above), lane by lane
          const I4 better = (cost < best_cost) | ((cost == best_cost) & (p < best_pos));
          best_cost = better ? cost : best_cost;
          best_pos = better ? p : best_pos;
          best_below = better ? I4(below <= above) : best_below;
        }
      } else {
        best_below = zi - 1;
        for (size_t i = 0; i < m; i += 4) {
          F4 p;
          std::memcpy(&p, cand + i, sizeof p);
          I4 nb = zi, na = zi;
          for (size_t k = 0; k < n; ++k) {
            nb -= lo[k] < p;
            na -= hi[k] > p;
          }
          F4 pb, pa;
          sah.child_probabilities(axis, p, pb, pa);
          const F4 cost = sah.cost(pb, pa, __builtin_convertvector(nb, F4), __builtin_convertvector(na, F4),
                                   (nb == zi) | (na == zi));
          const I4 better = (cost < best_cost) | ((cost == best_cost) & (p < best_pos));
          best_cost = better ? cost : best_cost;
          best_pos = better ? p : best_pos;
        }
      }
      float axis_cost = best_cost[0], axis_pos = best_pos[0];
      bool axis_below = best_below[0] != 0;
      for (int j = 1; j < 4; ++j)
        if (best_cost[j] < axis_cost || (best_cost[j] == axis_cost && best_pos[j] < axis_pos)) {
          axis_cost = best_cost[j];
          axis_pos = best_pos[j];
          axis_below = best_below[j] != 0;
        }
      const Side axis_side = axis_below ? Side::kBelow : Side::kAbove;
      if (axis_cost < best.cost) best = {axis, axis_pos, axis_cost, axis_side};
    }
    return best;
  }

  // Wald & Havran's sweep over sorted events: at equal positions, ends come before planar
  // events before starts, so the counts at each candidate are exact.
  Split find_exact_sweep(const Bounds3& box, const Ref* refs, size_t n) const {
    enum : uint32_t { kEnd = 0, kPlanar = 1, kStart = 2 };
    // An event is one 64-bit key: the position's bits made to sort as unsigned integers
    // (±0 alike, as they compare equal), the type, the event's index (keeping the sort
    // stable, like std::sort's insertion sort of a few events); its position is kept aside.
    const auto key = [](float pos, uint32_t type, size_t index) {
      const float canonical = pos + 0.0f;  // -0 → +0
      uint32_t u;
      std::memcpy(&u, &canonical, sizeof u);
      u = (u & 0x80000000u) ? ~u : (u | 0x80000000u);
      return (uint64_t(u) << 32) | (uint64_t(type) << 30) | uint64_t(index);
    };
    const SahEval sah(box, opt_);
    Split best;
    thread_local std::vector<uint64_t> keys;  // reused: small nodes are many
    thread_local std::vector<float> positions;
    if (2 * n >= (size_t(1) << 30)) throw Error("too many references for an exact sweep");
    keys.resize(2 * n);
    positions.resize(2 * n);
    for (int axis = 0; axis < 3; ++axis) {
      const float box_lo = box.min[axis], box_hi = box.max[axis];
      if (!(box_hi > box_lo)) continue;
      uint64_t* const ev = keys.data();
      float* const at = positions.data();
      size_t m = 0;
      for (size_t k = 0; k < n; ++k) {
        const float* const b = &refs[k].box.min.x;
        const float lo = b[axis], hi = b[3 + axis];
        if (lo == hi) {
          at[m] = lo;
          ev[m] = key(lo, kPlanar, m);
          ++m;
        } else {
          at[m] = lo;
          ev[m] = key(lo, kStart, m);
          ++m;
          at[m] = hi;
          ev[m] = key(hi, kEnd, m);
          ++m;
        }
      }
      // Insertion sort for the usual dozen events (the keys are distinct: any sort gives
      // the same order).
      if (m > 32) {
        std::sort(ev, ev + m);
      } else {
        for (size_t i = 1; i < m; ++i) {
          const uint64_t e = ev[i];
          size_t j = i;
          for (; j > 0 && e < ev[j - 1]; --j) ev[j] = ev[j - 1];
          ev[j] = e;
        }
      }
      size_t nb = 0, na = n;
      for (size_t i = 0; i < m;) {
        const float pos = at[ev[i] & 0x3FFFFFFFu];
        const uint64_t group = (ev[i] >> 32) << 2;  // the position's class, type bits clear
        size_t ends = 0, planar = 0, starts = 0;
        for (; i < m && (ev[i] >> 30) == (group | kEnd); ++i) ++ends;
        for (; i < m && (ev[i] >> 30) == (group | kPlanar); ++i) ++planar;
        for (; i < m && (ev[i] >> 30) == (group | kStart); ++i) ++starts;
        na -= planar + ends;
        if (pos > box_lo && pos < box_hi) {
          float cost_below, cost_above;
          sah.planar_pair(axis, pos, nb, na, planar, cost_below, cost_above);
          const float cost = std::min(cost_below, cost_above);
          if (cost < best.cost)
            best = {axis, pos, cost, cost_below <= cost_above ? Side::kBelow : Side::kAbove};
        }
        nb += starts + planar;
      }
    }
    return best;
  }

  void make_leaf(Chunk& out, const Bounds3& box, const Ref* refs, size_t n, int depth) const {
    if (n >= (size_t(1) << 30))
      throw Error("a kd-tree leaf of " + std::to_string(n) + " primitives: more than a node can count (2^30)");
    out.nodes.push_back(zk_make_leaf(static_cast<zk_u32>(out.leaf_primitives.size()), static_cast<zk_u32>(n)));
    for (size_t i = 0; i < n; ++i) out.leaf_primitives.push_back(refs[i].prim);
    ++out.leaves;
    if (n == 0) ++out.empty_leaves;
    out.depth = std::max(out.depth, depth);
    out.sah_area_cost += opt_.intersect_cost * static_cast<double>(n) * box.surface_area();
  }

  // A straddling reference's bounds in both children: a triangle clipped exactly (perfect
  // splits, clip_triangle.h); a sphere's box cut to the child, or nothing when the sphere
  // does not reach into it.
  //
  // Clipping rounds: a triangle that touches a child within rounding error of its faces
  // might be clipped away although a ray could still meet it there. Clipping to the box
  // grown by a few ulps of the scene keeps such slivers (a few more references, no misses);
  // the result is then cut to the child's part of the reference's box.
  void clip_reference(const Ref& r, int axis, float pos, const Bounds3& below, const Bounds3& above, Bounds3& bb,
                      Bounds3& ab) const {
    if (r.prim < mesh_.triangle_count()) {
      const BoxV rb = kd::to_v(r.box);
      const BoxV below_box = kd::intersect(rb, kd::to_v(below)), above_box = kd::intersect(rb, kd::to_v(above));
      const F4 margin = splat(clip_margin_);
      BoxV bv, av;
      // The reference's box (within the node) grown, then each side of the plane grown.
      kd::clip_triangle_split(tris_[r.prim], {rb.lo - margin, rb.hi + margin}, axis, pos + clip_margin_,
                              pos - clip_margin_, bv, av);
      bb = kd::to_bounds(kd::is_empty(bv) ? bv : kd::intersect(bv, below_box));
      ab = kd::to_bounds(kd::is_empty(av) ? av : kd::intersect(av, above_box));
      return;
    }
    const Bounds3 below_box = intersect(r.box, below), above_box = intersect(r.box, above);
    const Sphere3& s = spheres_[r.prim - mesh_.triangle_count()];
    const float reach = s.radius + clip_margin_;
    const Vec3 nb = glm::clamp(s.center, below.min, below.max), na = glm::clamp(s.center, above.min, above.max);
    bb = glm::dot(nb - s.center, nb - s.center) <= reach * reach ? below_box : Bounds3{};
    ab = glm::dot(na - s.center, na - s.center) <= reach * reach ? above_box : Bounds3{};
  }

  const Mesh& mesh_;
  const TriVerts* tris_;
  const size_t triangle_count_ = mesh_.triangle_count();
  const std::vector<Sphere3>& spheres_;
  const KdBuildOptions& opt_;
  const int max_depth_;
  const bool parallel_;  // big nodes bin and partition on all threads
  const float clip_margin_;
  TaskGroup* const tasks_;  // where subtree tasks go (null: all in one chunk, this thread)
};

// The statistics of a chunk and its subtrees, summed in depth-first order.
void sum_stats(const Chunk& c, size_t& leaves, size_t& empty_leaves, int& depth, double& sah_area_cost) {
  leaves += c.leaves;
  empty_leaves += c.empty_leaves;
  depth = std::max(depth, c.depth);
  sah_area_cost += c.sah_area_cost;
  for (const Chunk::Subtree& s : c.subtrees) sum_stats(*s.chunk, leaves, empty_leaves, depth, sah_area_cost);
}

// The root references and the triangles' vertices for primitives [begin, end): triangles
// (ids 0 … T-1) and spheres (T …) that can be hit, with their bounds, written from `out` on;
// returns how many.
size_t make_references(const Mesh& mesh, const std::vector<Sphere3>& spheres, size_t begin, size_t end,
                       TriVerts* tris, Ref* out, Bounds3& bounds) {
  const size_t t = mesh.triangle_count();
  size_t m = 0;
  for (size_t i = begin; i < std::min(end, t); ++i) {
    const Vec3 a = mesh.vertex(i, 0), b = mesh.vertex(i, 1), c = mesh.vertex(i, 2);
    tris[i] = {{a, b, c}};
    if (!within_coordinate_limit(a) || !within_coordinate_limit(b) || !within_coordinate_limit(c))
      throw Error("kd-tree: triangle " + std::to_string(i) + " has a vertex beyond ±1e18 or not a number (" +
                  (mesh.source.empty() ? std::string("a mesh") : mesh.source) +
                  "); zrak accepts coordinates with |x| <= 1e18, where the build's extents stay finite");
    if (is_degenerate(a, b, c)) continue;
    Bounds3 box;
    box.extend(a);
    box.extend(b);
    box.extend(c);
    out[m++] = {box, static_cast<uint32_t>(i), 0};
    bounds.extend(box);
  }
  for (size_t i = std::max(begin, t); i < end; ++i) {
    const Sphere3& s = spheres[i - t];
    if (!(s.radius > 0.0f) || !is_finite(s.center) || !std::isfinite(s.radius)) continue;  // nothing to hit
    Bounds3 box;
    box.min = s.center - Vec3(s.radius);
    box.max = s.center + Vec3(s.radius);
    if (!within_coordinate_limit(box.min) || !within_coordinate_limit(box.max))
      throw Error("kd-tree: sphere " + std::to_string(i - t) + " reaches beyond ±1e18; zrak accepts coordinates " +
                  "with |x| <= 1e18, where the build's extents stay finite");
    out[m++] = {box, static_cast<uint32_t>(i), 0};
    bounds.extend(box);
  }
  return m;
}

}  // namespace

KdTree build_kdtree(const Mesh& mesh, const KdBuildOptions& options) {
  static const std::vector<Sphere3> kNoSpheres;
  return build_kdtree(mesh, kNoSpheres, options);
}

KdTree build_kdtree(const Mesh& mesh, const std::vector<Sphere3>& spheres, const KdBuildOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  KdTree tree;
  // One reference per primitive at the root, and no node holds more references than its
  // parent: clipping sends a straddling reference to both children, so it adds references
  // to the tree but each child gets at most one of each of its parent's. At most INT_MAX
  // primitives thus keep every node's counts within the 32-bit int lanes of the binned SAH
  // (Binning::best_split), and the ids below ZK_MISS.
  static_assert(size_t(INT_MAX) < size_t(ZK_MISS), "primitive ids must stay below ZK_MISS");
  const size_t primitives = mesh.triangle_count() + spheres.size();
  if (primitives > size_t(INT_MAX))
    throw Error("too many primitives for a kd-tree: " + std::to_string(primitives) +
                " (at most 2^31 - 1, the binned SAH counts references in 32-bit ints)");
  const bool parallel = options.parallel && Pool::instance().threads() > 1;

  // References for every primitive that can be hit, in id order; a big mesh in slices on
  // all threads, each written where its first primitive's would go, then moved up over
  // the gaps the primitives left out leave (none, usually).
  // (Raw arrays: every element is written before it is read, nothing to zero first.)
  CachedArray<TriVerts> tris(mesh.triangle_count());
  RefArray refs(primitives);
  size_t n = 0;
  const size_t slices = parallel ? std::min<size_t>(4 * Pool::instance().threads(), primitives / kMinSlice) : 0;
  if (slices > 1) {
    std::vector<size_t> count(slices);
    std::vector<Bounds3> part_bounds(slices);
    for_slices(slices, [&](size_t s) {
      const size_t begin = primitives * s / slices, end = primitives * (s + 1) / slices;
      count[s] = make_references(mesh, spheres, begin, end, tris.get(), refs.get() + begin, part_bounds[s]);
    });
    for (size_t s = 0; s < slices; ++s) {
      const size_t begin = primitives * s / slices;
      if (n != begin) std::memmove(static_cast<void*>(refs.get() + n), refs.get() + begin, count[s] * sizeof(Ref));
      n += count[s];
      tree.bounds.extend(part_bounds[s]);
    }
  } else {
    n = make_references(mesh, spheres, 0, primitives, tris.get(), refs.get(), tree.bounds);
  }

  int max_depth = options.max_depth;
  if (max_depth <= 0)
    max_depth = static_cast<int>(std::lround(8.0 + 1.3 * std::log2(static_cast<double>(std::max<size_t>(n, 1)))));
  max_depth = std::min(max_depth, ZK_KD_MAX_DEPTH);

  const Vec3 magnitude = glm::max(glm::abs(tree.bounds.min), glm::abs(tree.bounds.max));
  const float clip_margin = tree.bounds.empty() ? 0.0f : 4e-7f * std::max({magnitude.x, magnitude.y, magnitude.z});

  // The tree: this thread builds from the root, subtrees go to the pool as tasks. Every
  // task is waited for before the chunks (which they write into) and this frame go, even
  // when one throws.
  Chunk root;
  root.reserve_for(parallel ? std::min<size_t>(n, kMinTask) : n);
  {
    TaskGroup tasks;
    const Builder builder(mesh, tris.get(), spheres, options, max_depth, parallel, clip_margin,
                          parallel ? &tasks : nullptr);
    std::exception_ptr error;
    try {
      builder.build(root, tree.bounds, refs.get(), n, 0, 0);
    } catch (...) {
      error = std::current_exception();
    }
    if (parallel) Pool::instance().wait(tasks);
    if (error) std::rethrow_exception(error);
  }
  refs.reset();
  tris.reset();
  Arena::of_this_thread().trim(kArenaKeep);
  BlockCache::instance().trim(kCacheKeep);

  count_totals(root);
  KdBuildStats& s = tree.stats;
  double sah_area_cost = 0.0;
  sum_stats(root, s.leaves, s.empty_leaves, s.depth, sah_area_cost);
  ZK_ASSERT(s.depth <= ZK_KD_MAX_DEPTH, "kd-tree deeper than the device traversal stack");
  // The 8-byte node keeps child indices and leaf counts in 30 bits, leaf offsets in 32.
  if (root.total_nodes >= (size_t(1) << 30) || root.total_entries >= (size_t(1) << 32))
    throw Error("the kd-tree over " + std::to_string(n) + " primitives would have " +
                std::to_string(root.total_nodes) + " nodes and " + std::to_string(root.total_entries) +
                " leaf entries: more than its 8-byte nodes can index (2^30 nodes, 2^32 entries)");

  // The chunks into the one depth-first array, each subtree's by a task of its own.
  tree.nodes.resize(root.total_nodes);
  tree.leaf_primitives.resize(root.total_entries);
  if (parallel && !root.subtrees.empty()) {
    TaskGroup writes;
    std::exception_ptr error;
    try {
      write_chunk(root, tree.nodes.data(), tree.leaf_primitives.data(), 0, 0, &writes);
    } catch (...) {
      error = std::current_exception();
    }
    Pool::instance().wait(writes);
    if (error) std::rethrow_exception(error);
  } else {
    write_chunk(root, tree.nodes.data(), tree.leaf_primitives.data(), 0, 0, nullptr);
  }

  s.primitives = n;
  s.nodes = tree.nodes.size();
  s.references = tree.leaf_primitives.size();
  s.max_depth = max_depth;
  const size_t full = s.leaves - s.empty_leaves;
  s.mean_leaf_primitives = full > 0 ? static_cast<double>(s.references) / static_cast<double>(full) : 0.0;
  const double root_area = tree.bounds.surface_area();
  s.sah_cost = root_area > 0.0 ? sah_area_cost / root_area : 0.0;
  s.build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return tree;
}

void run_in_parallel(size_t count, const std::function<void(size_t)>& job) {
  if (count == 0) return;
  Pool& pool = Pool::instance();
  TaskGroup group;
  for (size_t i = 1; i < count; ++i) pool.submit(group, [&job, i] { job(i); }, true);
  std::exception_ptr error;
  try {
    job(0);
  } catch (...) {
    error = std::current_exception();
  }
  pool.wait(group);
  if (error) std::rethrow_exception(error);
}

}  // namespace zrak

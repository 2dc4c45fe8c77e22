// zrak-import: the model importer process (docs/architecture.md, "Importer isolation"). zrak
// starts it once, on its first model, and keeps it: each request (a path and Assimp's
// post-processing flags) is read with Assimp here, and the scene goes back as Assimp's own
// assbin (host/scene/import_wire.h has the wire format). Assimp 5.2 crashes and aborts on
// malformed files; here that ends this process, which zrak reports as an error naming the
// file, and the next model starts a fresh one.
//
//   zrak-import [--memory-mb N]   (serves requests on fd 3; zrak passes N, its memory limit)
//
// Not for running by hand: zrak finds it ($ZRAK_IMPORTER, beside zrak, or the build tree).
#include <fcntl.h>
#include <limits.h>
#include <sys/resource.h>
#include <sys/uio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include <assimp/BlobIOSystem.h>
#include <assimp/Importer.hpp>
#include <assimp/scene.h>

#include "host/scene/import_wire.h"

// Assimp's assbin writer (code/AssetLib/Assbin/AssbinFileWriter.h, which Assimp does not
// install; libassimp exports it, and Exporter's "assbin" calls it).
namespace Assimp {
void DumpSceneToAssbin(const char* pFile, const char* cmd, IOSystem* pIOSystem, const aiScene* pScene, bool shortened,
                       bool compressed);
}

// AddressSanitizer (make test-sanitize, make fuzz) reserves terabytes of address space for its
// shadow memory and maps its heap as it goes: under RLIMIT_AS it could not allocate at all.
#if defined(__SANITIZE_ADDRESS__)
#define ZRAK_IMPORT_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ZRAK_IMPORT_ASAN 1
#endif
#endif
#ifndef ZRAK_IMPORT_ASAN
#define ZRAK_IMPORT_ASAN 0
#endif

namespace {

using namespace zrak::import_wire;

constexpr int kFd = kChildFd;

// false at end of file (zrak is gone or done) or on an error.
bool read_all(void* data, size_t n) {
  auto* p = static_cast<char*>(data);
  while (n > 0) {
    const ssize_t got = ::read(kFd, p, n);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return false;
    p += got;
    n -= static_cast<size_t>(got);
  }
  return true;
}

// A reply: the status and its sections, written with one writev where the socket takes it
// all, so that zrak wakes once per reply, not once per field.
class Reply {
 public:
  explicit Reply(Status status) : status_(static_cast<uint32_t>(status)) { add(&status_, 4); }
  void section(const void* data, size_t n) {
    sizes_.push_back(n);
    add(&sizes_.back(), 8);
    add(data, n);
  }
  void send() {
    size_t first = 0;
    while (first < pieces_.size()) {
      const int count = static_cast<int>(std::min<size_t>(pieces_.size() - first, IOV_MAX));
      const ssize_t put = ::writev(kFd, &pieces_[first], count);
      if (put < 0 && errno == EINTR) continue;
      if (put <= 0) std::_Exit(1);  // zrak is gone: nobody to answer
      // Past what went out; a piece half written keeps its rest.
      size_t left = static_cast<size_t>(put);
      while (first < pieces_.size() && left >= pieces_[first].iov_len) left -= pieces_[first++].iov_len;
      if (left > 0) {
        pieces_[first].iov_base = static_cast<char*>(pieces_[first].iov_base) + left;
        pieces_[first].iov_len -= left;
      }
    }
  }

 private:
  void add(const void* data, size_t n) {
    if (n > 0) pieces_.push_back({const_cast<void*>(data), n});
  }
  uint32_t status_;
  std::deque<uint64_t> sizes_;  // stable addresses for the iovecs
  std::vector<iovec> pieces_;
};

void reply_error(const std::string& message) {
  Reply reply(Status::error);
  reply.section(message.data(), message.size());
  reply.send();
}

// ZRAK_IMPORTER_TEST_FAULT, on purpose (zrak sends it with the request it applies to).
void misbehave(Fault fault) {
  switch (fault) {
    case Fault::none:
      return;
    case Fault::segv:
      std::signal(SIGSEGV, SIG_DFL);  // past a sanitizer's handler, as without one
      std::raise(SIGSEGV);
      break;
    case Fault::abort:
      std::abort();
    case Fault::hang:
      for (;;) ::pause();
    case Fault::oom: {
      // No limit under ASan (above), whose allocator aborts instead: the limit's exit status.
      if (ZRAK_IMPORT_ASAN) std::_Exit(kExitOutOfMemory);
      // Address space until the limit: reserved, never touched (no real memory is used).
      std::vector<void*> held;
      for (;;) held.push_back(::operator new(size_t(64) << 20));
    }
  }
}

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

void serve(const std::string& path, unsigned flags) {
  const auto start = std::chrono::steady_clock::now();
  Assimp::Importer importer;
  std::string error;
  const aiScene* scene = read_scene(importer, path, flags, error);
  if (scene == nullptr) return reply_error(error);
  // The importer's own scene: it may be changed before the export copies it.
  aiScene& mutable_scene = const_cast<aiScene&>(*scene);
  const std::string extras = encode_extras(*scene);
  prepare_for_assbin(mutable_scene);
  const double read_ms = ms_since(start);
  const auto export_start = std::chrono::steady_clock::now();
  // Assimp's assbin writer itself, not Exporter::ExportToBlob("assbin"), which deep-copies the
  // scene first (with no post-processing asked of it, for nothing): that copy was 40 % of the
  // export's time on an 800K-triangle mesh. The same bytes either way.
  std::unique_ptr<aiExportDataBlob> blob;
  try {
    Assimp::BlobIOSystem io;
    Assimp::DumpSceneToAssbin(io.GetMagicFileName(), "zrak-import", &io, scene, /*shortened=*/false,
                              /*compressed=*/false);
    blob.reset(io.GetBlobChain());
  } catch (const std::exception& e) {
    return reply_error(std::string("cannot pass the scene on (assbin): ") + e.what());
  }
  if (!blob) return reply_error("cannot pass the scene on: assbin wrote nothing");
  if (blob->next != nullptr) return reply_error("cannot pass the scene on: assbin wrote more than one file");
  // assbin's chunk sizes are 32-bit: a scene of 4 GiB or more would not read back.
  if (blob->size >= (uint64_t(1) << 32))
    return reply_error("the scene is too large to pass on (" + std::to_string(blob->size >> 20) +
                       " MiB of assbin; the limit is 4 GiB): ZRAK_IMPORT_IN_PROCESS=1 reads it without the importer process");
  const double timing[2] = {read_ms, ms_since(export_start)};
  Reply reply(Status::scene);
  reply.section(blob->data, blob->size);
  reply.section(extras.data(), extras.size());
  reply.section(timing, sizeof timing);
  reply.send();
}

}  // namespace

int main(int argc, char** argv) {
  unsigned long long memory_mb = 0;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--memory-mb") == 0 && i + 1 < argc) {
      memory_mb = std::strtoull(argv[++i], nullptr, 10);
    } else {
      std::fprintf(stderr, "usage: zrak-import [--memory-mb N] (started by zrak, serving on fd 3)\n");
      return 2;
    }
  }
  if (::fcntl(kFd, F_GETFD) < 0) {
    std::fprintf(stderr, "zrak-import: zrak starts this program (it serves requests on fd 3, which is not open)\n");
    return 2;
  }
  if (memory_mb > 0 && !ZRAK_IMPORT_ASAN) {
    const rlim_t bytes = static_cast<rlim_t>(memory_mb) << 20;
    const rlimit limit{bytes, bytes};
    if (::setrlimit(RLIMIT_AS, &limit) != 0) {
      std::fprintf(stderr, "zrak-import: setrlimit(RLIMIT_AS, %llu MiB): %s\n", memory_mb, std::strerror(errno));
      return 2;
    }
  }
  // A failed allocation is the memory limit: say so with the exit status zrak knows.
  std::set_new_handler([] { std::_Exit(kExitOutOfMemory); });

  for (;;) {
    uint32_t header[4];  // magic, flags, fault, path size
    if (!read_all(header, sizeof header)) return 0;  // zrak closed its end: done
    if (header[0] != kRequestMagic) {
      std::fprintf(stderr, "zrak-import: a request without the magic number\n");
      return 2;
    }
    std::string path(header[3], '\0');
    if (!read_all(path.data(), path.size())) return 0;
    misbehave(static_cast<Fault>(header[2]));
    serve(path, header[1]);
  }
}

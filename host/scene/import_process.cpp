#include "host/scene/import_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "host/core/check.h"
#include "host/core/log.h"
#include "host/scene/import_wire.h"

extern char** environ;

namespace zrak::assimp_import {
namespace {

namespace fs = std::filesystem;
using namespace import_wire;
using Clock = std::chrono::steady_clock;

constexpr double kDefaultTimeoutSeconds = 120.0;
constexpr uint64_t kDefaultMemoryCapMb = 16384;
constexpr size_t kOutputTailBytes = 4096;  // of what the process printed, kept for the log

const char* env(const char* name) {
  const char* value = std::getenv(name);
  return value && *value ? value : nullptr;
}

std::string format_number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  return text;
}

double timeout_seconds() {
  const char* text = env("ZRAK_IMPORT_TIMEOUT_S");
  if (!text) return kDefaultTimeoutSeconds;
  char* end = nullptr;
  const double s = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(s) || s <= 0.0)
    throw Error(std::string("ZRAK_IMPORT_TIMEOUT_S='") + text + "': expected a number of seconds above 0");
  return s;
}

uint64_t memory_limit_mb() {
  if (const char* text = env("ZRAK_IMPORT_MEMORY_MB")) {
    char* end = nullptr;
    const unsigned long long mb = std::strtoull(text, &end, 10);
    if (end == text || *end != '\0' || text[0] == '-' || mb == 0 || mb > (uint64_t(1) << 40))
      throw Error(std::string("ZRAK_IMPORT_MEMORY_MB='") + text + "': expected a whole number of MiB above 0");
    return mb;
  }
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return kDefaultMemoryCapMb;
  return std::min<uint64_t>(kDefaultMemoryCapMb, (uint64_t(pages) * uint64_t(page)) >> 20);
}

Fault test_fault() {
  const char* text = env("ZRAK_IMPORTER_TEST_FAULT");
  if (!text) return Fault::none;
  const std::string f = text;
  if (f == "segv") return Fault::segv;
  if (f == "abort") return Fault::abort;
  if (f == "hang") return Fault::hang;
  if (f == "oom") return Fault::oom;
  throw Error("ZRAK_IMPORTER_TEST_FAULT='" + f + "': expected segv, abort, hang or oom");
}

std::string signal_name(int sig) {
  switch (sig) {
    case SIGSEGV: return "SIGSEGV";
    case SIGABRT: return "SIGABRT";
    case SIGBUS: return "SIGBUS";
    case SIGFPE: return "SIGFPE";
    case SIGILL: return "SIGILL";
    case SIGKILL: return "SIGKILL";
    case SIGTERM: return "SIGTERM";
    case SIGTRAP: return "SIGTRAP";
    case SIGSYS: return "SIGSYS";
    case SIGPIPE: return "SIGPIPE";
    default: return "signal " + std::to_string(sig);
  }
}

// --- Finding zrak-import (as image_io.cpp finds its OpenImageIO module) --------------------

// $ZRAK_IMPORTER, then beside the executable, then where the build put it.
std::vector<std::string> importer_candidates() {
  std::vector<std::string> paths;
  if (const char* path = env("ZRAK_IMPORTER")) paths.push_back(path);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const std::string name = fs::path(ZRAK_IMPORTER_PATH).filename().string();
  if (!ec) paths.push_back((exe.parent_path() / name).string());
  paths.push_back(ZRAK_IMPORTER_PATH);
  return paths;
}

std::string find_importer() {
  std::string tried;
  for (const std::string& path : importer_candidates()) {
    std::error_code ec;
    if (fs::is_regular_file(path, ec) && ::access(path.c_str(), X_OK) == 0) {
      if (!tried.empty() && env("ZRAK_IMPORTER"))
        log_warn("ZRAK_IMPORTER=" + std::string(env("ZRAK_IMPORTER")) + " is not used:" + tried + "\n  using " + path);
      return path;
    }
    tried += "\n  " + path + (fs::exists(path, ec) ? ": not an executable file" : ": does not exist");
  }
  throw Error("models are read by zrak's importer process, zrak-import, which was not found:" + tried +
              "\n  (build the target zrak-import, or set ZRAK_IMPORTER to it)");
}

// --- The process ---------------------------------------------------------------------------

struct Reply {
  std::unique_ptr<char[]> assbin;
  size_t assbin_size = 0;
  std::string extras;
  double read_ms = 0.0, export_ms = 0.0;  // in the importer process
};

// One zrak-import, started when first needed and again after it failed. Not thread-safe:
// import_scene holds a mutex around request().
class ImporterProcess {
 public:
  // Sends the request and waits for the reply. Assimp's own error is InputError(path,
  // "cannot load: ..."); a process that crashes, runs out of time or memory, or garbles its
  // reply is stopped, and the InputError says which.
  Reply request(const std::string& path, unsigned flags) {
    const Fault fault = test_fault();
    const double timeout = timeout_seconds();
    std::string message;
    put_u32(message, kRequestMagic);
    put_u32(message, flags);
    put_u32(message, static_cast<uint32_t>(fault));
    put_bytes(message, path.data(), path.size());

    if (pid_ < 0) start();
    if (!send_all(message)) {
      // It died while idle (killed from outside): once more with a fresh one.
      reap(false);
      start();
      if (!send_all(message)) fail(path, "the model importer process stopped before it read the request");
    }
    deadline_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout));
    timeout_ = timeout;

    Reply reply;
    std::optional<std::string> error;  // Assimp's
    try {
      uint32_t status = 0;
      receive(path, &status, 4);
      if (status == static_cast<uint32_t>(Status::error)) {
        error = receive_section(path);
      } else if (status == static_cast<uint32_t>(Status::scene)) {
        reply.assbin_size = receive_size(path);
        reply.assbin.reset(new char[std::max<size_t>(reply.assbin_size, 1)]);
        receive(path, reply.assbin.get(), reply.assbin_size);
        reply.extras = receive_section(path);
        const std::string timing = receive_section(path);
        if (timing.size() != 2 * sizeof(double)) garbled(path);
        std::memcpy(&reply.read_ms, timing.data(), sizeof(double));
        std::memcpy(&reply.export_ms, timing.data() + sizeof(double), sizeof(double));
      } else {
        garbled(path);
      }
    } catch (...) {
      // Half a reply (an allocation failed here, say) leaves the process out of step: stop it.
      if (pid_ >= 0) reap(true);
      throw;
    }
    if (!output_.empty()) {
      log_debug(path + ": the model importer printed: " + output_);
      output_.clear();
    }
    if (error) throw InputError(path, "cannot load: " + *error);
    return reply;
  }

  // At exit: closing the socket ends the process (it reads end of file), which is then
  // waited for, so that it does not outlive zrak and its time counts as zrak's.
  void shut_down() {
    if (pid_ < 0) return;
    ::close(sock_);  // not shutdown(): a forked copy of zrak exiting must not end the parent's
    sock_ = -1;
    reap(false);
  }

 private:
  void start() {
    const std::string program = find_importer();
    memory_mb_ = memory_limit_mb();
    int sv[2], out[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0)
      throw Error(std::string("cannot start the model importer: socketpair: ") + std::strerror(errno));
    if (::pipe2(out, O_CLOEXEC) != 0) {
      const int e = errno;
      ::close(sv[0]);
      ::close(sv[1]);
      throw Error(std::string("cannot start the model importer: pipe: ") + std::strerror(e));
    }
    // Big buffers: a reply of a few MiB then goes over in one write, without a wake-up of
    // each side per 200 KiB (the default), which costs on a busy machine.
    for (int fd : sv)
      for (int option : {SO_SNDBUF, SO_RCVBUF}) {
        const int bytes = 4 << 20;
        ::setsockopt(fd, SOL_SOCKET, option, &bytes, sizeof bytes);
      }
    // The child's ends above every fd the actions write (0..3), so that each dup2 is a real
    // one (it clears close-on-exec; a dup2 onto itself would not).
    const int child_sock = ::fcntl(sv[1], F_DUPFD_CLOEXEC, 10);
    const int child_out = ::fcntl(out[1], F_DUPFD_CLOEXEC, 10);
    ::close(sv[1]);
    ::close(out[1]);

    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, child_out, 1);  // Assimp must not write on zrak's stdout
    posix_spawn_file_actions_adddup2(&actions, child_out, 2);
    posix_spawn_file_actions_adddup2(&actions, child_sock, kChildFd);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t none, defaults;
    sigemptyset(&none);
    sigemptyset(&defaults);
    for (int s : {SIGSEGV, SIGABRT, SIGBUS, SIGFPE, SIGILL, SIGPIPE, SIGTERM, SIGINT, SIGHUP, SIGQUIT, SIGCHLD})
      sigaddset(&defaults, s);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setsigdefault(&attr, &defaults);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);

    const std::string memory = std::to_string(memory_mb_);
    std::vector<char*> argv = {const_cast<char*>(program.c_str()), const_cast<char*>("--memory-mb"),
                               const_cast<char*>(memory.c_str()), nullptr};
    pid_t pid = -1;
    const int rc = ::posix_spawn(&pid, program.c_str(), &actions, &attr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
    ::close(child_sock);
    ::close(child_out);
    if (rc != 0) {
      ::close(sv[0]);
      ::close(out[0]);
      throw Error("cannot start the model importer " + program + ": " + std::strerror(rc));
    }
    ::fcntl(out[0], F_SETFL, ::fcntl(out[0], F_GETFL) | O_NONBLOCK);
    pid_ = pid;
    sock_ = sv[0];
    out_ = out[0];
    output_.clear();
    log_debug("started the model importer " + program + " (pid " + std::to_string(pid) + ", " + memory +
              " MiB address space)");
  }

  bool send_all(const std::string& data) {
    size_t done = 0;
    while (done < data.size()) {
      const ssize_t n = ::send(sock_, data.data() + done, data.size() - done, MSG_NOSIGNAL);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return false;
      done += static_cast<size_t>(n);
    }
    return true;
  }

  // Keeps the end of what the process printed (Assimp's assertion messages, glibc's).
  void drain_output() {
    char buffer[4096];
    for (;;) {
      const ssize_t n = ::read(out_, buffer, sizeof buffer);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return;
      output_.append(buffer, static_cast<size_t>(n));
      if (output_.size() > kOutputTailBytes) output_.erase(0, output_.size() - kOutputTailBytes);
    }
  }

  // Reads n bytes of the reply before the deadline; else the process is stopped and the
  // import fails.
  void receive(const std::string& path, void* data, size_t n) {
    auto* p = static_cast<char*>(data);
    while (n > 0) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline_ - Clock::now()).count();
      if (left <= 0) timed_out(path);
      pollfd fds[2] = {{sock_, POLLIN, 0}, {out_, POLLIN, 0}};
      const int ready = ::poll(fds, out_ >= 0 ? 2 : 1, static_cast<int>(std::min<long long>(left, 1 << 30)));
      if (ready < 0 && errno == EINTR) continue;
      if (ready < 0) fail(path, std::string("the model importer could not be waited for: ") + std::strerror(errno));
      if (fds[1].revents) {
        drain_output();
        if (fds[1].revents & (POLLHUP | POLLERR)) {
          ::close(out_);
          out_ = -1;
        }
      }
      if (fds[0].revents == 0) continue;
      const ssize_t got = ::recv(sock_, p, n, 0);
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) died(path);
      p += got;
      n -= static_cast<size_t>(got);
    }
  }

  uint64_t receive_size(const std::string& path) {
    uint64_t size = 0;
    receive(path, &size, 8);
    if (size > kMaxSection) garbled(path);
    return size;
  }

  std::string receive_section(const std::string& path) {
    std::string s(receive_size(path), '\0');
    receive(path, s.data(), s.size());
    return s;
  }

  // Waits for the process to end (killing it first, or when it does not end by itself soon:
  // it closed its socket, so it is exiting) and forgets it. The exit status; -1 when unknown.
  int reap(bool kill_first) {
    if (pid_ < 0) return -1;
    if (kill_first) ::kill(pid_, SIGKILL);
    int status = -1;
    const auto give_up = Clock::now() + std::chrono::seconds(5);
    for (;;) {
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      if (r == pid_) break;
      if (r < 0 && errno != EINTR) {  // reaped elsewhere (a SIGCHLD handler): status unknown
        status = -1;
        break;
      }
      if (Clock::now() > give_up) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (out_ >= 0) {
      drain_output();
      ::close(out_);
    }
    if (sock_ >= 0) ::close(sock_);
    pid_ = -1;
    sock_ = out_ = -1;
    return status;
  }

  [[noreturn]] void fail(const std::string& path, const std::string& what) {
    const std::string output = output_;
    if (pid_ >= 0) reap(true);
    if (!output.empty()) log_debug(path + ": the model importer printed: " + output);
    output_.clear();
    throw InputError(path, what);
  }

  [[noreturn]] void timed_out(const std::string& path) {
    fail(path, "the model importer took longer than " + format_number(timeout_) +
                   " s: the file is malformed or too large (ZRAK_IMPORT_TIMEOUT_S raises the limit)");
  }

  [[noreturn]] void garbled(const std::string& path) {
    fail(path, "the model importer's reply is garbled: the file is malformed or not supported");
  }

  // The socket closed: the process ended. Why is the error.
  [[noreturn]] void died(const std::string& path) {
    const int status = reap(false);
    const std::string output = output_;
    output_.clear();
    if (!output.empty()) log_debug(path + ": the model importer printed: " + output);
    if (status != -1 && WIFSIGNALED(status))
      throw InputError(path, "the model importer crashed (" + signal_name(WTERMSIG(status)) +
                                 "): the file is malformed or not supported");
    if (status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == kExitOutOfMemory)
      throw InputError(path, "the model importer needed more than " + std::to_string(memory_mb_) +
                                 " MiB: the file is malformed or too large (ZRAK_IMPORT_MEMORY_MB raises the limit)");
    // A sanitizer (make test-sanitize, make fuzz) ends the process itself, with its summary.
    if (const size_t at = output.rfind("SUMMARY: "); at != std::string::npos) {
      std::string summary = output.substr(at + 9);
      summary = summary.substr(0, summary.find('\n'));
      throw InputError(path, "the model importer crashed (" + summary + "): the file is malformed or not supported");
    }
    // Its last line says why (a missing library, a bad request).
    std::string last = output;
    while (!last.empty() && (last.back() == '\n' || last.back() == '\r')) last.pop_back();
    if (const size_t nl = last.rfind('\n'); nl != std::string::npos) last.erase(0, nl + 1);
    const std::string how = status == -1 ? "stopped" : "exited with status " + std::to_string(WEXITSTATUS(status));
    throw InputError(path, "the model importer " + how + " before it answered" + (last.empty() ? "" : ": " + last));
  }

  pid_t pid_ = -1;
  int sock_ = -1;  // ours of the socket pair
  int out_ = -1;   // what the process prints (stdout and stderr), non-blocking
  uint64_t memory_mb_ = 0;
  std::string output_;
  Clock::time_point deadline_;
  double timeout_ = 0.0;
};

std::mutex importer_mutex;

// Never destroyed: a process that outlives main (static destructors, detached threads) may
// still import. At exit the importer process is ended and waited for, unless a thread is in
// the middle of an import (then it ends by itself when zrak's end of its socket closes).
ImporterProcess& importer_process() {
  static ImporterProcess* process = [] {
    std::atexit([] {
      if (!importer_mutex.try_lock()) return;
      importer_process().shut_down();
      importer_mutex.unlock();
    });
    return new ImporterProcess;
  }();
  return *process;
}

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

File read_in_process(const std::string& path, unsigned flags) {
  const auto start = Clock::now();
  File file;
  file.importer = std::make_unique<Assimp::Importer>();
  std::string error;
  file.scene = read_scene(*file.importer, path, flags, error);
  if (file.scene == nullptr) throw InputError(path, "cannot load: " + error);
  log_debug(path + ": read by Assimp in this process (ZRAK_IMPORT_IN_PROCESS) in " + format_number(ms_since(start)) +
            " ms");
  return file;
}

File read_in_child(const std::string& path, unsigned flags) {
  const auto start = Clock::now();
  Reply reply;
  {
    std::lock_guard<std::mutex> lock(importer_mutex);
    reply = importer_process().request(path, flags);
  }
  const double request_ms = ms_since(start);
  const auto read_back = Clock::now();
  File file;
  file.importer = std::make_unique<Assimp::Importer>();
  file.scene = file.importer->ReadFileFromMemory(reply.assbin.get(), reply.assbin_size, 0, "assbin");
  if (file.scene == nullptr)
    throw InputError(path, std::string("cannot load: the model importer's scene did not read back: ") +
                               file.importer->GetErrorString());
  // The importer's own scene: the names assbin does not carry go back in.
  if (!apply_extras(const_cast<aiScene&>(*file.scene), reply.extras.data(), reply.extras.size()))
    throw InputError(path, "cannot load: the model importer's names do not fit its scene");
  log_debug(path + ": read by the importer process in " + format_number(reply.read_ms) + " ms, its assbin (" +
            format_number(double(reply.assbin_size) / 1048576.0) + " MiB) written in " +
            format_number(reply.export_ms) + " ms, the request took " + format_number(request_ms) +
            " ms, reading the assbin back " + format_number(ms_since(read_back)) + " ms");
  return file;
}

}  // namespace

File import_scene(const std::string& path, unsigned flags) {
  const char* in_process = env("ZRAK_IMPORT_IN_PROCESS");
  if (in_process && std::strcmp(in_process, "0") != 0) return read_in_process(path, flags);
  return read_in_child(path, flags);
}

}  // namespace zrak::assimp_import

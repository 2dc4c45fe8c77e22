#include "host/core/file_io.h"

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "host/core/check.h"

namespace zrak {
namespace fs = std::filesystem;

namespace {

std::string errno_text(int e) { return std::strerror(e); }

// A unique temporary name in `dir`, keeping `path`'s extension last
// ("out/a.png" → "out/.a.png.tmp-1234-1.png").
std::string temporary_in(const fs::path& dir, const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  const std::string name = "." + path.filename().string() + ".tmp-" + std::to_string(getpid()) + "-" +
                           std::to_string(++counter) + path.extension().string();
  return (dir / name).string();
}

// Writes all of `data` to `fd`, retrying short writes and EINTR; returns 0 or the errno.
int write_all(int fd, const char* data, size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return EIO;
    data += n;
    size -= static_cast<size_t>(n);
  }
  return 0;
}

// Copies the file `from` into the existing non-regular file `to` (opened for writing, never
// created or truncated as a file would be); returns "" or why it failed.
std::string copy_into(const std::string& from, const std::string& to) {
  const int in = ::open(from.c_str(), O_RDONLY | O_CLOEXEC);
  if (in < 0) return errno_text(errno);
  const int out = ::open(to.c_str(), O_WRONLY | O_CLOEXEC);
  if (out < 0) {
    const int e = errno;
    ::close(in);
    return errno_text(e);
  }
  std::vector<char> buffer(size_t(1) << 16);
  int error = 0;
  for (;;) {
    const ssize_t n = ::read(in, buffer.data(), buffer.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      error = errno;
      break;
    }
    if (n == 0) break;
    if ((error = write_all(out, buffer.data(), static_cast<size_t>(n))) != 0) break;
  }
  ::close(in);
  if (::close(out) != 0 && error == 0) error = errno;
  return error != 0 ? errno_text(error) : std::string();
}

}  // namespace

namespace {
std::string& root_storage() {
  static std::string root = [] {
    const char* env = std::getenv("ZRAK_READ_ROOT");
    return env && *env ? fs::weakly_canonical(fs::absolute(env)).string() : std::string();
  }();
  return root;
}
}  // namespace

void set_read_root(const std::string& dir) {
  if (dir.empty()) {
    root_storage().clear();
    ::unsetenv("ZRAK_READ_ROOT");
    return;
  }
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Error("--root " + dir + ": not a directory");
  root_storage() = fs::canonical(dir, ec).string();
  if (ec) throw Error("--root " + dir + ": " + ec.message());
  ::setenv("ZRAK_READ_ROOT", root_storage().c_str(), 1);  // the model importer's process reads by it too
}

const std::string& read_root() { return root_storage(); }

bool path_within(const std::string& path, const std::string& root) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  const fs::path r = fs::weakly_canonical(fs::absolute(root, ec), ec);
  auto pi = p.begin();
  for (auto ri = r.begin(); ri != r.end(); ++ri, ++pi) {
    if (ri->empty()) continue;  // a trailing separator
    if (pi == p.end() || *pi != *ri) return false;
  }
  return true;
}

void require_within_read_root(const std::string& path) {
  const std::string& root = read_root();
  if (!root.empty() && !path_within(path, root))
    throw InputError(path, "is outside the directory scenes may read from (--root " + root + ")");
}

std::vector<char> read_file(const std::string& path) {
  require_within_read_root(path);
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(path, "is a directory, not a file");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(path, std::string("cannot open file (") + std::strerror(errno) + ")");
  struct Close {
    int fd;
    ~Close() { ::close(fd); }
  } closer{fd};
  // A regular file's size up front (one allocation; one byte more, so that the first read
  // also sees the end), then whatever is there: a file that grows, a device or a pipe is
  // read to its end in blocks, up to 1 GiB (/dev/zero must not take all the memory).
  struct stat st {};
  const bool regular = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
  constexpr size_t kMaxStream = size_t(1) << 30;
  std::vector<char> data(regular ? static_cast<size_t>(st.st_size) + 1 : size_t(1) << 16);
  size_t size = 0;
  for (;;) {
    if (size == data.size()) {
      if (!regular && size >= kMaxStream)
        throw InputError(path, "more than 1 GiB from a device or pipe: give a file");
      data.resize(2 * data.size());
    }
    const ssize_t n = ::read(fd, data.data() + size, data.size() - size);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(path, std::string("cannot read file (") + std::strerror(errno) + ")");
    if (n == 0) break;
    size += static_cast<size_t>(n);
  }
  data.resize(size);
  return data;
}

std::string output_target(const std::string& path) {
  fs::path p(path);
  for (int links = 0;; ++links) {
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(p, ec))) return p.string();
    if (links == 40) throw Error(path + ": cannot write: more than 40 symbolic links (a loop?)");
    const fs::path target = fs::read_symlink(p, ec);
    if (ec) throw Error(path + ": cannot write: cannot read the symbolic link " + p.string() + " (" + ec.message() + ")");
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
}

void check_writable_path(const std::string& given) {
  const std::string path = output_target(given);
  std::error_code ec;
  const fs::path p(path);
  if (fs::is_directory(p, ec)) throw Error(given + ": is a directory; give a file name to write");
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  if (!fs::is_directory(dir, ec)) throw Error(given + ": cannot write: the directory " + dir.string() + " does not exist");
}

void write_output(const std::string& path, const std::function<void(const std::string& tmp)>& write) {
  const fs::path target(output_target(path));
  std::error_code ec;
  const fs::file_status status = fs::status(target, ec);
  const bool in_place = fs::exists(status) && !fs::is_regular_file(status) && !fs::is_directory(status);
  if (fs::is_directory(status)) throw Error(path + ": is a directory; give a file name to write");
  // A device or FIFO gets the bytes of a temporary made elsewhere (never a file beside it:
  // as root that would replace /dev/full with a regular file).
  const fs::path dir = in_place ? fs::temp_directory_path(ec)
                                : (target.parent_path().empty() ? fs::path(".") : target.parent_path());
  const std::string tmp = temporary_in(dir, target);
  struct Remove {
    const std::string& file;
    ~Remove() { std::remove(file.c_str()); }  // a no-op once renamed
  } remove_tmp{tmp};
  write(tmp);
  if (in_place) {
    const std::string why = copy_into(tmp, target.string());
    if (!why.empty()) throw Error(path + ": cannot write (" + why + ")");
    return;
  }
  if (std::rename(tmp.c_str(), target.c_str()) != 0) throw Error(path + ": cannot write (" + errno_text(errno) + ")");
}

void write_file_atomic(const std::string& path, const void* data, size_t size) {
  write_output(path, [&](const std::string& tmp) {
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) throw Error(path + ": cannot write (" + errno_text(errno) + ")");
    int error = write_all(fd, static_cast<const char*>(data), size);
    if (::close(fd) != 0 && error == 0) error = errno;  // the last flush can fail too (disk full)
    if (error != 0) throw Error(path + ": cannot write (" + errno_text(error) + ")");
  });
}

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace zrak

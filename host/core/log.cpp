#include "host/core/log.h"

#include <atomic>
#include <cstdlib>

namespace zrak {
namespace {

LogLevel initial_level() {
  const char* env = std::getenv("ZRAK_LOG");
  if (env == nullptr) return LogLevel::kInfo;
  const std::string v(env);
  if (v == "quiet" || v == "0") return LogLevel::kQuiet;
  if (v == "debug" || v == "2") return LogLevel::kDebug;
  return LogLevel::kInfo;
}

std::atomic<int> g_level{static_cast<int>(initial_level())};

void emit(const char* prefix, const std::string& message) {
  std::fprintf(stderr, "zrak: %s%s\n", prefix, message.c_str());
}

}  // namespace

LogLevel log_level() { return static_cast<LogLevel>(g_level.load()); }
void set_log_level(LogLevel level) { g_level = static_cast<int>(level); }

void log_info(const std::string& message) {
  if (log_level() >= LogLevel::kInfo) emit("", message);
}
void log_debug(const std::string& message) {
  if (log_level() >= LogLevel::kDebug) emit("debug: ", message);
}
void log_warn(const std::string& message) { emit("warning: ", message); }

}  // namespace zrak

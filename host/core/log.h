// Minimal logging to stderr. Libraries never print to stdout: that belongs to the CLI.
#pragma once

#include <cstdio>
#include <string>

namespace zrak {

enum class LogLevel { kQuiet = 0, kInfo = 1, kDebug = 2 };

LogLevel log_level();
void set_log_level(LogLevel level);

void log_info(const std::string& message);
void log_debug(const std::string& message);
void log_warn(const std::string& message);

}  // namespace zrak

// A progress bar on stderr when it is a terminal; nothing when it is a file or a pipe.
#pragma once

#include <cstdio>
#include <string>

#include <unistd.h>

namespace zrak::cli {

inline void show_progress(double done, const std::string& label = "") {
  static const bool terminal = isatty(STDERR_FILENO) != 0;
  if (!terminal) return;
  const int filled = static_cast<int>(done * 40.0 + 0.5);
  std::fprintf(stderr, "\r  [%s%s] %3.0f%% %s", std::string(filled, '#').c_str(), std::string(40 - filled, ' ').c_str(),
               done * 100.0, label.c_str());
  if (done >= 1.0) std::fprintf(stderr, "\n");
}

}  // namespace zrak::cli

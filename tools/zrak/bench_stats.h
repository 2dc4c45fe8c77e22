// What `zrak bench`'s tables share: printf into a string, and the median and spread of
// timed runs (after one warm-up run).
#pragma once

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace zrak {

#if defined(__GNUC__)
__attribute__((format(printf, 1, 2)))
#endif
inline std::string format(const char* fmt, ...) {
  char buffer[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buffer, sizeof buffer, fmt, args);
  va_end(args);
  return buffer;
}

// --- Median and spread of N timed runs ----------------------------------------------------

struct Summary {
  double median = 0.0, min = 0.0, max = 0.0;

  // Every run lay within this many percent of the median.
  double spread_percent() const {
    return median > 0.0 ? 100.0 * std::max(max - median, median - min) / median : 0.0;
  }
};

// Median, min and max of one or more figures.
inline Summary summarize(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  Summary s;
  s.median = n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
  s.min = values.front();
  s.max = values.back();
  return s;
}

// Calls `run` once to warm up (lazy initialisation, caches, thread pools), then `runs`
// times; summarises what those timed calls returned (each returns the figure to report).
template <typename Run>
Summary measure(int runs, Run&& run) {
  run();
  std::vector<double> values;
  for (int i = 0; i < runs; ++i) values.push_back(run());
  return summarize(std::move(values));
}

// "45.1 ±3%": about three significant digits, then the spread.
inline std::string format_summary(const std::optional<Summary>& s) {
  if (!s) return "-";
  const double v = s->median;
  const std::string value = v >= 100.0 ? format("%.0f", v) : v >= 10.0 ? format("%.1f", v) : format("%.2f", v);
  const double spread = s->spread_percent();
  return value + (spread >= 1.0 ? format(" ±%.0f%%", spread) : format(" ±%.1f%%", spread));
}

}  // namespace zrak

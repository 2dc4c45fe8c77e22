// Errors with context. Every error a user can cause is a zrak::Error whose message names
// what was wrong and where (file:line, element, limit); programs print it once and exit 1.
#pragma once

#include <stdexcept>
#include <string>

namespace zrak {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// Bad input in a file: the message starts with "path: " (and "line N: " when known).
class InputError : public Error {
 public:
  InputError(const std::string& path, const std::string& what)
      : Error(path + ": " + what), path_(path) {}
  InputError(const std::string& path, long line, const std::string& what)
      : Error(path + ":" + std::to_string(line) + ": " + what), path_(path) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace zrak

// An internal invariant; failing it is a bug in zrak, not bad input.
#define ZK_ASSERT(cond, msg)                                                            \
  do {                                                                                  \
    if (!(cond))                                                                        \
      throw ::zrak::Error(std::string("internal error: ") + (msg) + " (" #cond ") at " + \
                          __FILE__ + ":" + std::to_string(__LINE__));                  \
  } while (0)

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

// What a file said, for an error message: in single quotes, at most 40 characters (then
// "…"), every byte that is not printable ASCII as \xNN. A message never repeats more of a
// stranger's file than that (an include of /etc/passwd must not print its first line).
inline std::string quote_excerpt(const std::string& text) {
  static const char* hex = "0123456789abcdef";
  std::string out = "'";
  const size_t n = text.size() < 40 ? text.size() : 40;
  for (size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out + (text.size() > n ? "…'" : "'");
}

// A name from a file (a texture path, a material name) as a message prints it: valid UTF-8
// as it is, every byte of an invalid sequence and every control character as \xNN.
inline std::string printable_name(const std::string& text) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  const auto escape = [&](unsigned char c) {
    out += "\\x";
    out += hex[c >> 4];
    out += hex[c & 15];
  };
  const size_t n = text.size();
  for (size_t i = 0; i < n;) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
    bool ok = len > 0 && i + len <= n;
    unsigned long cp = len == 1 ? c : len == 2 ? (c & 0x1f) : len == 3 ? (c & 0x0f) : (c & 0x07);
    for (size_t k = 1; ok && k < len; ++k) {
      const unsigned char cc = static_cast<unsigned char>(text[i + k]);
      ok = (cc >> 6) == 0x2;
      cp = (cp << 6) | (cc & 0x3f);
    }
    // Overlong forms, surrogates and code points past U+10FFFF are not UTF-8.
    if (ok && len > 1)
      ok = cp >= (len == 2 ? 0x80ul : len == 3 ? 0x800ul : 0x10000ul) && cp <= 0x10FFFFul && !(cp >= 0xD800ul && cp <= 0xDFFFul);
    if (ok && len == 1 && (c < 0x20 || c == 0x7f)) ok = false;
    if (!ok) {
      escape(c);
      ++i;
    } else {
      out.append(text, i, len);
      i += len;
    }
  }
  return out;
}

// An animation's time must be a number: NaN or ±inf has no place among the keys (a key
// search on NaN once read past the key array). Throws Error naming `what` otherwise.
inline void require_finite_time(double seconds, const std::string& what) {
  if (!(seconds - seconds == 0.0))  // false for NaN and ±inf, without <cmath>
    throw Error(what + ": the time " + std::to_string(seconds) + " is not a finite number of seconds");
}

}  // namespace zrak

// An internal invariant; failing it is a bug in zrak, not bad input.
#define ZK_ASSERT(cond, msg)                                                            \
  do {                                                                                  \
    if (!(cond))                                                                        \
      throw ::zrak::Error(std::string("internal error: ") + (msg) + " (" #cond ") at " + \
                          __FILE__ + ":" + std::to_string(__LINE__));                  \
  } while (0)

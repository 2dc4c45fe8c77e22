// Image sizes as users write them: "1024x768", or "512" for a square.
#pragma once

#include <charconv>
#include <string>
#include <string_view>

namespace zrak {

// The largest image side any program accepts (scene files, --size, bench --size).
constexpr int kMaxImageSide = 16384;

// A whole number in 1 … kMaxImageSide, the whole of `s`.
inline bool parse_image_side(std::string_view s, int& out) {
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size() && out >= 1 && out <= kMaxImageSide;
}

// "WxH" (or "WXH") or "N" (square); false unless both sides are in 1 … kMaxImageSide.
inline bool parse_image_size(const std::string& s, int& w, int& h) {
  const size_t x = s.find_first_of("xX");
  if (x == std::string::npos) return parse_image_side(s, w) && parse_image_side(s, h);
  return parse_image_side(std::string_view(s).substr(0, x), w) && parse_image_side(std::string_view(s).substr(x + 1), h);
}

}  // namespace zrak

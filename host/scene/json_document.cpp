#include "host/scene/json_document.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>

#include "host/core/check.h"
#include "host/core/file_io.h"

namespace zrak::json_doc {
namespace fs = std::filesystem;



std::string child_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}
std::string index_path(const std::string& parent, size_t i) {
  return parent + "[" + std::to_string(i) + "]";
}

[[noreturn]] void fail_at(const Document& doc, const std::string& path, const std::string& what) {
  const std::string message = path.empty() ? what : path + ": " + what;
  const auto it = doc.lines.find(path);
  if (it != doc.lines.end()) throw InputError(doc.path, it->second, message);
  throw InputError(doc.path, message);
}

namespace {

void append_utf8(std::string& s, unsigned cp) {
  if (cp < 0x80) {
    s += static_cast<char>(cp);
  } else if (cp < 0x800) {
    s += static_cast<char>(0xC0 | (cp >> 6));
    s += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    s += static_cast<char>(0xE0 | (cp >> 12));
    s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    s += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    s += static_cast<char>(0xF0 | (cp >> 18));
    s += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    s += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// Walks the text of a file nlohmann accepted (or stopped in at an overflowing number, which is
// then the first thing wrong in it) and records the line of every element. It also rejects what
// nlohmann lets through silently: a duplicate key (nlohmann keeps the last) and a number too
// large for a double (nlohmann throws without a position).
class LineIndexer {
 public:
  LineIndexer(const std::string& text, Document& doc) : t_(text), doc_(doc) {}

  void run() {
    if (t_.compare(0, 3, "\xEF\xBB\xBF") == 0) i_ = 3;
    value("", 0);
  }

 private:
  char peek(size_t ahead = 0) const { return i_ + ahead < t_.size() ? t_[i_ + ahead] : '\0'; }

  void skip_space() {
    while (i_ < t_.size()) {
      const char c = t_[i_];
      if (c == '\n') {
        ++line_;
        ++i_;
      } else if (c == ' ' || c == '\t' || c == '\r') {
        ++i_;
      } else if (c == '/' && peek(1) == '/') {
        // As nlohmann reads it: a line comment ends at \n, \r or \0 (the \0 with it). Reading it
        // to \n alone once put this walk out of step with the parse and into an endless loop.
        while (i_ < t_.size() && t_[i_] != '\n' && t_[i_] != '\r' && t_[i_] != '\0') ++i_;
        if (i_ < t_.size() && t_[i_] == '\0') ++i_;
      } else if (c == '/' && peek(1) == '*') {
        i_ += 2;
        while (i_ < t_.size() && !(t_[i_] == '*' && peek(1) == '/')) line_ += t_[i_++] == '\n';
        i_ += 2;
      } else {
        break;
      }
    }
  }

  unsigned hex4() {
    unsigned v = 0;
    for (int k = 0; k < 4 && i_ < t_.size(); ++k, ++i_) {
      const char c = t_[i_];
      v = v * 16 + static_cast<unsigned>(c <= '9' ? c - '0' : (c | 0x20) - 'a' + 10);
    }
    return v;
  }

  // A string token, decoded as nlohmann decodes it (so keys compare equal).
  std::string string_token() {
    std::string s;
    ++i_;  // opening quote
    while (i_ < t_.size() && t_[i_] != '"') {
      const char c = t_[i_++];
      if (c != '\\') {
        s += c;
        continue;
      }
      const char e = peek();
      ++i_;
      switch (e) {
        case 'b': s += '\b'; break;
        case 'f': s += '\f'; break;
        case 'n': s += '\n'; break;
        case 'r': s += '\r'; break;
        case 't': s += '\t'; break;
        case 'u': {
          unsigned cp = hex4();
          if (cp >= 0xD800 && cp < 0xDC00 && peek() == '\\' && peek(1) == 'u') {
            i_ += 2;
            cp = 0x10000 + ((cp - 0xD800) << 10) + (hex4() - 0xDC00);
          }
          append_utf8(s, cp);
          break;
        }
        default: s += e;
      }
    }
    ++i_;  // closing quote
    return s;
  }

  // Recursive, so the depth is bounded: a pathological file must not overflow the stack.
  void value(const std::string& path, int depth) {
    static constexpr int kMaxDepth = 256;
    if (depth > kMaxDepth)
      throw InputError(doc_.path, line_, path + ": nested deeper than " + std::to_string(kMaxDepth) + " levels");
    skip_space();
    doc_.lines.emplace(path, line_);  // an object member already holds its key's line
    const char c = peek();
    if (c == '{') {
      ++i_;
      std::set<std::string> seen;
      for (skip_space(); peek() == '"'; skip_space()) {
        const long key_line = line_;
        const std::string key = string_token();
        const std::string member = child_path(path, key);
        if (!seen.insert(key).second)
          throw InputError(doc_.path, key_line, member + ": duplicate key '" + key + "'");
        doc_.lines.emplace(member, key_line);
        skip_space();
        if (peek() == ':') ++i_;
        value(member, depth + 1);
        skip_space();
        if (peek() == ',') ++i_;
      }
      ++i_;  // closing brace
    } else if (c == '[') {
      ++i_;
      size_t index = 0;
      for (skip_space(); peek() != ']' && i_ < t_.size(); skip_space()) {
        value(index_path(path, index++), depth + 1);
        skip_space();
        if (peek() == ',') ++i_;
      }
      ++i_;
    } else if (c == '"') {
      string_token();
    } else {
      const size_t start = i_;
      while (i_ < t_.size() && std::string(",]}/ \t\r\n").find(t_[i_]) == std::string::npos) ++i_;
      const std::string token = t_.substr(start, i_ - start);
      // Every value moves the walk on; one that does not means the walk and nlohmann's parse
      // read the text differently: an error, never a loop.
      if (token.empty())
        throw InputError(doc_.path, line_, (path.empty() ? std::string("the file") : path) +
                                               ": cannot follow the file's structure here (unexpected " +
                                               quote_excerpt(std::string(1, peek())) + ")");
      if (!token.empty() && (token[0] == '-' || (token[0] >= '0' && token[0] <= '9')) &&
          !std::isfinite(std::strtod(token.c_str(), nullptr)))
        fail_at(doc_, path, "the number " + token + " is out of range (it would be infinite)");
    }
  }

  const std::string& t_;
  Document& doc_;
  size_t i_ = 0;
  long line_ = 1;
};

// nlohmann's message without its "[json.exception…] parse error at line L, column C: " prefix.
std::string nlohmann_detail(const std::string& what) {
  size_t at = what.find("column ");
  at = at == std::string::npos ? what.find("] ") : what.find(": ", at);
  return at == std::string::npos ? what : what.substr(at + 2);
}

}  // namespace

std::unique_ptr<Document> parse_document(const std::string& path) {
  const std::vector<char> bytes = read_file(path);
  const std::string text(bytes.begin(), bytes.end());
  auto doc = std::make_unique<Document>();
  doc->path = path;
  doc->dir = fs::path(path).parent_path();
  try {
    doc->root = json::parse(text, nullptr, /*allow_exceptions=*/true, /*ignore_comments=*/true);
  } catch (const json::parse_error& e) {
    // e.byte is the 1-based offset of the last byte read: the one that made the text invalid.
    const size_t at = std::min<size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    const long line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n');
    const size_t line_start = text.rfind('\n', at == 0 ? 0 : at - 1);
    const size_t column = line_start == std::string::npos || at == 0 ? at + 1 : at - line_start;
    throw InputError(path, line, "column " + std::to_string(column) + ": malformed JSON: " +
                                     nlohmann_detail(e.what()));
  } catch (const json::exception& e) {
    LineIndexer(text, *doc).run();  // finds an overflowing number with its line
    throw InputError(path, "malformed JSON: " + nlohmann_detail(e.what()));
  }
  LineIndexer(text, *doc).run();
  if (!doc->root.is_object())
    fail_at(*doc, "", std::string("a scene file holds one JSON object { … }, not a ") +
                          doc->root.type_name());
  return doc;
}

// --- Suggestions ---------------------------------------------------------------------------

namespace {

// Optimal string alignment distance: Levenshtein plus adjacent transpositions ("raduis").
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (size_t i = 1; i <= a.size(); ++i)
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

}  // namespace

// "unknown KIND 'word'; did you mean 'best'?" when one is close, else the list of known names.
std::string unknown_name(const std::string& kind, const std::string& word,
                         const std::vector<std::string>& known) {
  std::string best;
  size_t best_distance = std::max<size_t>(1, word.size() / 3) + 1;
  for (const std::string& k : known) {
    const size_t d = edit_distance(word, k);
    if (d < best_distance) best_distance = d, best = k;
  }
  std::string message = "unknown " + kind + " '" + word + "'";
  if (!best.empty()) return message + "; did you mean '" + best + "'?";
  if (known.empty()) return message + " (none are defined)";
  message += " (known: ";
  for (size_t i = 0; i < known.size(); ++i) message += (i ? ", " : "") + known[i];
  return message + ")";
}


}  // namespace zrak::json_doc

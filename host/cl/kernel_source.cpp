#include "host/cl/kernel_source.h"

#include <fstream>
#include <set>
#include <sstream>

#include "host/core/check.h"

namespace zrak {
namespace {

struct Expander {
  std::string dir;
  std::set<std::string> seen;
  std::ostringstream out;

  void expand(const std::string& rel, const std::string& included_from, int from_line) {
    if (!seen.insert(rel).second) return;  // every file once: the headers need no guards
    const std::string path = dir + "/" + rel;
    std::ifstream in(path);
    if (!in) {
      if (included_from.empty()) throw InputError(path, "cannot read kernel source");
      throw InputError("kernels/" + included_from, from_line, "cannot find included kernel file '" + rel + "'");
    }
    const std::string shown = "kernels/" + rel;
    out << "#line 1 \"" << shown << "\"\n";
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      const size_t first = line.find_first_not_of(" \t");
      if (first != std::string::npos && line.compare(first, 8, "#include") == 0) {
        const size_t q0 = line.find('"', first);
        const size_t q1 = q0 == std::string::npos ? q0 : line.find('"', q0 + 1);
        if (q1 != std::string::npos) {
          expand(line.substr(q0 + 1, q1 - q0 - 1), rel, number);
          out << "#line " << number + 1 << " \"" << shown << "\"\n";
          continue;
        }
      }
      out << line << '\n';
    }
  }
};

}  // namespace

std::string expand_kernel_source(const std::string& kernel_dir, const std::string& entry) {
  Expander e;
  e.dir = kernel_dir;
  e.expand(entry, "", 0);
  return e.out.str();
}

}  // namespace zrak

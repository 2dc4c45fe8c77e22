// A structural check of PLY files before Assimp reads them. Debian's Assimp 5.2 aborts the
// process (a failed internal assert), loops forever, or silently repeats faces on a
// truncated PLY; zrak walks the header and every element first, so such a file is one clear
// InputError instead.
#pragma once

#include <string>

namespace zrak {

// Throws InputError(path, line, what) when the header is malformed or the body holds fewer
// elements than the header declares (ASCII and both binary byte orders).
void check_ply_structure(const std::string& path);

}  // namespace zrak

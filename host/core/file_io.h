// Whole-file reads and atomic writes: a file a user already has is replaced only by a
// complete new one (written under a temporary name beside it, then renamed).
#pragma once

#include <string>
#include <vector>

namespace zrak {

// Throws InputError(path, "cannot open file") / "cannot read file".
std::vector<char> read_file(const std::string& path);

// A unique temporary name in the same directory as `path`, keeping its extension last
// ("out/a.png" → "out/.a.png.tmp-1234-1.png") so tools that choose a format by extension agree.
std::string temporary_path_for(const std::string& path);

// Renames `tmp` over `path`; on failure removes `tmp` and throws Error naming `path`.
void commit_temporary(const std::string& tmp, const std::string& path);

// Throws Error when `path` could not be written later: its directory is missing or `path`
// is a directory. Lets a command refuse before it has done all its work.
void check_writable_path(const std::string& path);

// Writes `size` bytes atomically (temporary_path_for + commit_temporary).
void write_file_atomic(const std::string& path, const void* data, size_t size);

}  // namespace zrak

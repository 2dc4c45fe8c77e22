// Whole-file reads and safe writes: a file a user already has is replaced only by a complete
// new one (written under a temporary name beside it, then renamed); a symbolic link is
// written through to its target, never replaced; a device or FIFO is written in place.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace zrak {

// Throws InputError(path, "cannot open file") / "cannot read file".
std::vector<char> read_file(const std::string& path);

// Where a file written to `path` lands: the final target when `path` is a symbolic link
// (followed link by link, at most 40 of them, a relative target taken from its link's
// directory), else `path` itself. Throws Error for a loop of links.
std::string output_target(const std::string& path);

// Throws Error when `path` could not be written later: its directory is missing or `path`
// is a directory. Lets a command refuse before it has done all its work.
void check_writable_path(const std::string& path);

// Writes the file `path` names (through symbolic links): `write(tmp)` makes the whole file at
// a temporary path whose extension is `path`'s (so a writer that picks the format by it
// agrees) and throws if it cannot. Then, when the target is a regular file or does not exist,
// the temporary (beside the target) is renamed over it; when it is anything else (a device
// such as /dev/full or /dev/stdout, a FIFO) its bytes are copied into it with every write and
// the close checked. The temporary is removed however this ends. Errors name `path` and why
// ("No space left on device").
void write_output(const std::string& path, const std::function<void(const std::string& tmp)>& write);

// Writes `size` bytes to `path` by write_output.
void write_file_atomic(const std::string& path, const void* data, size_t size);

// Where a scene's files may come from (`zrak render --root DIR`, for scenes strangers
// send): "" (the default) allows any file; a directory allows only files inside it, after
// following symbolic links and "..". read_file, read_image and every model import check it
// (the model importer's own reads of MTL files too); includes, models and textures outside
// it are refused. Process-wide: set it before loading. The environment variable
// ZRAK_READ_ROOT sets it for processes zrak starts (the model importer).
void set_read_root(const std::string& dir);
const std::string& read_root();
// Throws InputError(path, "is outside the allowed directory …") when a root is set and
// `path` does not lie within it.
void require_within_read_root(const std::string& path);
// The same as a test: whether `path` lies within `root` (both resolved).
bool path_within(const std::string& path, const std::string& root);

// `path`'s extension in lower case, with its dot (".ply"), or "".
std::string lower_extension(const std::string& path);

}  // namespace zrak

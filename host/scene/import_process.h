// Internal to host/scene: Assimp, isolated from zrak (docs/architecture.md, "Importer
// isolation"). assimp_import::read (assimp_import.h) reads every file through here.
//
// Assimp 5.2 crashes and aborts on malformed files, so it runs in a process of its own,
// tools/zrak-import, started on the first import and kept for the process's life. It reads the
// file and sends the scene back as Assimp's assbin, which is read back here into an Importer
// of this process: the File is what reading in-process gives (import_wire.h lists the little
// assbin does not carry, none of which zrak reads). One importer process serves all threads,
// one request at a time (a mutex; reading the reply back into a scene runs outside it).
//
// A crash, an abort, the wall-time limit or the memory limit is one InputError naming the file
// ("FILE: the model importer crashed (SIGSEGV): the file is malformed or not supported"), and
// the next import starts a fresh process. The environment:
//   ZRAK_IMPORTER              the zrak-import to run (else beside the executable, else the
//                              build tree's)
//   ZRAK_IMPORT_TIMEOUT_S      wall-time limit per file, seconds (default 120)
//   ZRAK_IMPORT_MEMORY_MB      address-space limit of the process, MiB (default: physical
//                              memory, at most 16384); read when the process starts
//   ZRAK_IMPORT_IN_PROCESS=1   read with Assimp in this process: for comparing and debugging
//                              only, UNSAFE (a malformed file crashes zrak; no limits apply)
//   ZRAK_IMPORTER_TEST_FAULT   segv|abort|hang|oom: the process misbehaves so, on purpose,
//                              on each request while set (for the tests; ignored in-process)
#pragma once

#include <string>

#include "host/scene/assimp_import.h"

namespace zrak::assimp_import {

// Reads `path` with Assimp's post-processing `flags` (and aiProcess_ValidateDataStructure
// first, import_wire.h's read_scene). Never a null scene: Assimp's errors are
// InputError(path, "cannot load: " + Assimp's message).
File import_scene(const std::string& path, unsigned flags);

}  // namespace zrak::assimp_import

// Whole-file reads and atomic writes. A run's outputs are written through a temp file and a
// rename, so that a kill never leaves a half-written file where a finished one is expected.
#pragma once

#include <string>

namespace lfgen {

// The file's bytes; throws lfgen::Error naming the file when it cannot be read.
std::string read_file(const std::string& path);
// Writes `bytes` to `path` atomically (PATH.tmp, then rename), creating missing parent
// folders; throws lfgen::Error naming the file on failure. An existing file stays as it was
// until the new one is complete.
void write_file_atomic(const std::string& path, const std::string& bytes);

}  // namespace lfgen

// Whole-file reads and atomic writes. A run's outputs are written through a temp file and a
// rename, so that a kill never leaves a half-written file where a finished one is expected.
#pragma once

#include <cstddef>
#include <limits>
#include <string>

namespace lfgen {

// Largest file lfgen reads as a user's text input (spec, configs, task, curriculum, layout and
// mapping files): 64 MiB. Such files are written by hand or by lfgen itself and are tiny (a
// spec ~1 KiB, a search's curriculum.json ~100 KiB); the cap bounds what reading one holds (its
// bytes, once), and the readers bound the rest: the JSON reader counts values as it reads
// (base/json_parse.h: a 63 MiB file takes at most ~190 MiB in all), the spec's YAML is refused
// past 1 MiB (oomdp/spec.h).
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{64} << 20;

// The file's bytes; throws lfgen::Error naming the file when it cannot be read, is not a
// regular file, or holds more than `max_bytes` bytes.
std::string read_file(const std::string& path,
                      std::size_t max_bytes = std::numeric_limits<std::size_t>::max());
// Makes `dir` (and its parents) if missing and checks that a file can be written in it; throws
// lfgen::Error naming the folder, the reason and the remedy otherwise. Commands call it on
// their output folder before any work, so that an unwritable --out fails at once, not hours in.
void prepare_output_dir(const std::string& dir);
// Writes `bytes` to `path` atomically (PATH.tmp, then rename), creating missing parent
// folders; throws lfgen::Error naming the file on failure. An existing file stays as it was
// until the new one is complete.
void write_file_atomic(const std::string& path, const std::string& bytes);

}  // namespace lfgen

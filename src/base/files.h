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
// With `finished` (a file name), a folder that holds that file (a finished run's last output)
// may be unwritable: reading a finished run back writes nothing (write_file_if_changed), so it
// works on a read-only disk; whatever it would have to write fails naming the file.
void prepare_output_dir(const std::string& dir, const std::string& finished = "");
// Whether this process may create files in `dir` (access(2), W_OK).
bool folder_writable(const std::string& dir);
// Writes `bytes` to `path` atomically (PATH.tmp, then rename), creating missing parent
// folders; throws lfgen::Error naming the file on failure. An existing file stays as it was
// until the new one is complete.
void write_file_atomic(const std::string& path, const std::string& bytes);
// write_file_atomic, unless `path` already holds exactly `bytes`: a command that reads a finished
// run back and finds its outputs as they were writes nothing.
void write_file_if_changed(const std::string& path, const std::string& bytes);

}  // namespace lfgen

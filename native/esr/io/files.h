// esr/io/files.h: paths checked before any work starts, and files written all or nothing.
// A run that fails (bad input, a broken promise, a full disk, Ctrl-C) leaves no file behind
// and no half-written one: every output goes to a temporary file beside its path first, and
// the temporaries are renamed over their paths only once all of them are complete
// (docs/DESIGN.md#paths-and-writes).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace esr {

/// Throws InvalidInputError naming `role` (e.g. "INPUT", "--density-weights") and `path`
/// unless it names a file that can be read: it exists, is a regular file (or a named pipe,
/// which the readers take too) and opens for reading.
void check_readable_file(const std::string& path, const std::string& role);

/// Throws InvalidInputError naming `role` and `path` unless a file can be written there: the
/// path is not a folder, and its folder exists and is writable.
void check_writable_file(const std::string& path, const std::string& role);

/// Writes every (path, contents) pair or none: each to a temporary file in the same folder,
/// flushed to disk, then all renamed into place. When a write or a rename fails, the
/// temporaries and the files already renamed are removed, and RemeshError names the path.
void write_files_atomically(const std::vector<std::pair<std::string, std::string>>& files);

}  // namespace esr

// File input and output with the guarantees every multinav tool gives: clear errors naming the
// file, bounded reads, and atomic writes (temporary file in the same folder, then rename), so an
// interrupted run never leaves a truncated output.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace multinav {

/// A file could not be read or written; the message names the file and the reason.
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads a whole regular file of at most `max_bytes`. Throws FileError for a missing file, a
/// directory, an unreadable or oversized file.
std::string read_text_file(const std::string& path, std::size_t max_bytes);

/// Writes `data` to `path` atomically. Throws FileError (nothing created or changed) when the
/// folder does not exist or is not writable, or `path` is a directory.
void write_file_atomic(const std::string& path, std::string_view data);

/// Checks, before long work starts, that `path` could be written (its folder exists and is
/// writable, and it is not a directory). Throws FileError otherwise. Creates nothing.
void check_writable(const std::string& path);

}  // namespace multinav

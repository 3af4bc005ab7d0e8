// File input and output with the guarantees every multinav tool gives: clear errors naming the
// file, bounded reads, and atomic writes (temporary file in the same folder, then rename), so an
// interrupted run never leaves a truncated output.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "scenes/foundation/input_error.hpp"

namespace multinav {

/// A file could not be read or written; the message names the file and the reason.
class FileError : public InputError {
 public:
  using InputError::InputError;
};

/// Reads a whole regular file of at most `max_bytes`. Throws FileError for a missing file, a
/// directory, an unreadable or oversized file.
std::string read_text_file(const std::string& path, std::size_t max_bytes);

/// Writes `data` to `path` atomically. Throws FileError (nothing created or changed) when the
/// folder does not exist or is not writable, or `path` is a directory or a special file.
void write_file_atomic(const std::string& path, std::string_view data);

/// The most a temporary name adds to its target's name: a staged output is written through
/// write_file_atomic, so NAME.tmp.PID.N.tmp.PID.N, each suffix at most ".tmp." + 7 digits of PID
/// (Linux's pid_max is at most 2^22) + "." + 10 digits of the counter.
inline constexpr std::size_t kMaxTempSuffixBytes = 2 * (5 + 7 + 1 + 10);

/// Throws FileError when `path` contains a NUL byte (the system would see a shorter name).
void check_no_nul(const std::string& path);

/// Checks, before long work starts, that `path` could be written: no NUL byte, not a directory
/// nor a special file (FIFO, device, socket), its folder exists and a file of its temporary
/// name's length can be created there (probed, then removed), so a name that fits only without
/// the temporary suffix is refused now, not after the run. Throws FileError otherwise.
void check_writable(const std::string& path);

/// A file a command reads or writes, with the option or argument that named it (for messages).
struct NamedPath {
  std::string what;
  std::string path;
};

/// Checks, before any work, that every output can be written (check_writable), that no two
/// outputs are the same file, and that no output is one of the inputs (the same file by device
/// and inode, or by canonical path when it does not exist yet). Throws FileError naming both.
void check_outputs(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs);

/// The temporary name write_file_atomic and StagedOutputs use for `path`: PATH.tmp.PID.N.
std::string temp_path_for(const std::string& path);

/// Removes this program's stale temporary files of `path`: entries PATH.tmp.PID.N in its folder
/// (nothing else, nowhere else) whose process PID is not running (left by a SIGKILL). Returns how
/// many were removed; errors are ignored (a sweep never fails a command).
int sweep_temp_files(const std::string& path);

/// Bytes an unprivileged writer may still write in the folder of `path` (UINT64_MAX if unknown).
std::uint64_t free_bytes(const std::string& path);

/// Several outputs that appear together or not at all: each is written to its temporary name,
/// and commit() renames them all over their targets once every one was written. Destroyed
/// without commit (an error, a full disk), it removes what it wrote: no target is created or
/// changed. A staged folder (frames) is a temporary folder inside the target folder whose files
/// are moved into it on commit.
/// The name a staged folder's temporary folder is made from (DIR/frames, so DIR/frames.tmp.PID.N).
std::string staged_folder_prefix(const std::string& dir);

/// A folder of numbered files (frames) staged as a whole.
struct StagedFolder {
  std::string dir;
  /// Create `dir` (its parent must exist); it is removed again unless commit() succeeds.
  bool create = false;
  /// The sequence's names are PREFIX<digits>SUFFIX: on commit, such files in `dir` that the new
  /// sequence does not have (the tail of a longer earlier sequence) are removed, so the folder
  /// holds one sequence, not a mix.
  std::string sequence_prefix, sequence_suffix;
};

class StagedOutputs {
 public:
  StagedOutputs() = default;
  StagedOutputs(const StagedOutputs&) = delete;
  StagedOutputs& operator=(const StagedOutputs&) = delete;
  ~StagedOutputs();

  /// The temporary path to write `path`'s content to (by any writer, e.g. write_file_atomic).
  std::string stage(const std::string& path);
  /// Creates (when `folder.create`) the folder, and returns a temporary folder inside it for files
  /// that commit() moves into it.
  std::string stage_folder(const StagedFolder& folder);
  /// Writes `data` to `path`'s temporary file.
  void write(const std::string& path, std::string_view data);
  /// Renames everything staged over its targets. Throws FileError if a rename fails.
  void commit();
  /// `message` with every temporary name replaced by its target's (for errors of the writers).
  std::string translate(std::string message) const;

 private:
  struct Entry {
    std::string target, temp;
    bool folder = false;
    StagedFolder sequence;  // for folders
  };
  std::vector<Entry> entries_;
  /// Folders stage_folder created, removed by the destructor unless committed.
  std::vector<std::string> created_;
};

}  // namespace multinav

#include "scenes/foundation/file_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

namespace multinav {
namespace {

std::string folder_of(const std::string& path) {
  const std::filesystem::path p(path);
  const auto parent = p.parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

/// What a file of this mode is, for "is a FIFO, not a regular file".
const char* kind_of(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

/// The longest name the system takes in `folder` (NAME_MAX, 255 on Linux file systems).
std::size_t name_max(const std::string& folder) {
  const long n = ::pathconf(folder.c_str(), _PC_NAME_MAX);
  return n > 0 ? static_cast<std::size_t>(n) : 255;
}

}  // namespace

void check_no_nul(const std::string& path) {
  const auto at = path.find('\0');
  if (at != std::string::npos) {
    throw FileError(path.substr(0, at) + "\\0...: the file name contains a NUL byte");
  }
}

std::string read_text_file(const std::string& path, std::size_t max_bytes) {
  check_no_nul(path);
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    throw FileError(path + ": cannot open: " + std::strerror(errno));
  }
  if (S_ISDIR(st.st_mode)) throw FileError(path + ": is a directory, expected a file");
  if (!S_ISREG(st.st_mode)) throw FileError(path + ": not a regular file");
  if (static_cast<std::size_t>(st.st_size) > max_bytes) {
    throw FileError(path + ": file is " + std::to_string(st.st_size) + " bytes, larger than the " +
                    std::to_string(max_bytes) + "-byte limit");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path + ": cannot open: " + std::strerror(errno));
  std::string data;
  data.resize(static_cast<std::size_t>(st.st_size));
  in.read(data.data(), static_cast<std::streamsize>(data.size()));
  if (in.gcount() != static_cast<std::streamsize>(data.size())) {
    throw FileError(path + ": read failed");
  }
  return data;
}

namespace {

/// What write_file_atomic checks itself: a name, no special file, an existing folder.
void check_target(const std::string& path) {
  if (path.empty()) throw FileError("output path is empty");
  check_no_nul(path);
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw FileError(path + ": is a directory, expected a file name");
    // Renaming over a FIFO or a device would replace it with a regular file (as root, /dev/null).
    if (!S_ISREG(st.st_mode)) {
      throw FileError(path + ": is " + std::string(kind_of(st.st_mode)) +
                      ", not a regular file; outputs are written as regular files");
    }
  } else if (errno != ENOENT) {
    throw FileError(path + ": cannot use as an output: " + std::strerror(errno));
  }
  const std::string folder = folder_of(path);
  if (::stat(folder.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    throw FileError(path + ": folder " + folder + " does not exist");
  }
}

}  // namespace

void check_writable(const std::string& path) {
  check_target(path);
  const std::string folder = folder_of(path);
  const std::string name = std::filesystem::path(path).filename().string();
  const std::size_t longest = name_max(folder);
  if (name.size() + kMaxTempSuffixBytes > longest) {
    throw FileError(
        path + ": the file name is " + std::to_string(name.size()) +
        " bytes; an output name may have at most " +
        std::to_string(longest > kMaxTempSuffixBytes ? longest - kMaxTempSuffixBytes : 0) +
        " (its temporary name adds up to " + std::to_string(kMaxTempSuffixBytes) +
        " to the system's " + std::to_string(longest) + ")");
  }
  // The real test of the folder (a read-only or virtual file system such as /sys passes access()):
  // create and remove a file of the temporary names' shape, which a sweep removes if we die here.
  // The folder's times are put back afterwards (where we may): a refused request changes nothing.
  struct stat before {};
  const bool have_times = ::stat(folder.c_str(), &before) == 0;
  const std::string probe = temp_path_for(temp_path_for(path));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw FileError(path + ": folder " + folder + " is not writable: " + std::strerror(errno));
  }
  ::close(fd);
  ::unlink(probe.c_str());
  if (have_times) {
    const struct timespec times[2] = {before.st_atim, before.st_mtim};
    ::utimensat(AT_FDCWD, folder.c_str(), times, 0);
  }
}

std::string temp_path_for(const std::string& path) {
  // Unique within the process and across processes: pid plus a counter.
  static std::atomic<unsigned> counter{0};
  return path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter.fetch_add(1));
}

void write_file_atomic(const std::string& path, std::string_view data) {
  // Not check_writable: a staged output's temporary file comes here, and its name already has one
  // suffix; creating the temporary file tests the folder.
  check_target(path);
  const std::string tmp = temp_path_for(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int error = errno;
    if (error == EACCES || error == EPERM || error == EROFS) {
      throw FileError(path + ": folder " + folder_of(path) +
                      " is not writable: " + std::strerror(error));
    }
    throw FileError(path + ": cannot create temporary file: " + std::strerror(error));
  }
  std::size_t written = 0;
  while (written < data.size()) {
    const ssize_t n = ::write(fd, data.data() + written, data.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      throw FileError(path + ": write failed: " + why);
    }
    written += static_cast<std::size_t>(n);
  }
  // No fsync: the guarantee is against interrupted runs (signals, kills), not power loss, and
  // frame sequences write hundreds of files.
  if (::close(fd) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw FileError(path + ": write failed: " + why);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw FileError(path + ": cannot replace: " + why);
  }
}

namespace {

/// The file's identity when it exists, else its canonical path: two spellings of one file match.
struct FileId {
  bool exists = false;
  dev_t dev = 0;
  ino_t ino = 0;
  std::string canonical;
  bool operator==(const FileId& o) const {
    return exists == o.exists && (exists ? dev == o.dev && ino == o.ino : canonical == o.canonical);
  }
};

FileId file_id(const std::string& path) {
  FileId id;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    id.exists = true;
    id.dev = st.st_dev;
    id.ino = st.st_ino;
  }
  std::error_code ec;
  id.canonical =
      std::filesystem::weakly_canonical(std::filesystem::absolute(path, ec), ec).string();
  if (ec) id.canonical = path;
  return id;
}

/// PID of a name "PREFIX.tmp.PID.N" made by temp_path_for (or the temporary file of such a name,
/// "PREFIX.tmp.PID.N.tmp.PID.M", a staged output being written), or 0 if `name` is not one.
long temp_owner(const std::string& name, const std::string& prefix) {
  const std::string head = prefix + ".tmp.";
  if (name.size() <= head.size() || name.compare(0, head.size(), head) != 0) return 0;
  std::size_t i = head.size();
  auto digits = [&](long* value) {
    const std::size_t first = i;
    long v = 0;
    while (i < name.size() && name[i] >= '0' && name[i] <= '9' && i - first < 12) {
      v = v * 10 + (name[i] - '0');
      ++i;
    }
    if (value != nullptr) *value = v;
    return i > first;
  };
  long pid = 0;
  if (!digits(&pid) || i >= name.size() || name[i] != '.') return 0;
  ++i;
  if (!digits(nullptr)) return 0;
  if (i == name.size() || name.compare(i, 5, ".tmp.") == 0) return pid;
  return 0;
}

}  // namespace

void check_outputs(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs) {
  std::vector<FileId> ids;
  for (const NamedPath& out : outputs) {
    if (out.path.empty()) throw FileError(out.what + ": empty file name");
    check_writable(out.path);
    const FileId id = file_id(out.path);
    for (const NamedPath& in : inputs) {
      if (!in.path.empty() && file_id(in.path) == id) {
        throw FileError(out.path + ": " + out.what + " would overwrite the input " + in.what + " " +
                        in.path + "; choose another file name");
      }
    }
    for (std::size_t k = 0; k < ids.size(); ++k) {
      if (ids[k] == id) {
        throw FileError(out.path + ": given as both " + outputs[k].what + " and " + out.what +
                        "; every output needs its own file");
      }
    }
    ids.push_back(id);
  }
}

int sweep_temp_files(const std::string& path) {
  if (path.empty()) return 0;
  const std::filesystem::path p(path);
  const std::string prefix = p.filename().string();
  if (prefix.empty()) return 0;
  std::error_code ec;
  const std::filesystem::path folder = folder_of(path);
  int removed = 0;
  for (std::filesystem::directory_iterator it(folder, ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const long pid = temp_owner(name, prefix);
    if (pid <= 0) continue;
    // A running process (ours included) may still be writing it.
    if (pid == static_cast<long>(::getpid()) || ::kill(static_cast<pid_t>(pid), 0) == 0 ||
        errno != ESRCH) {
      continue;
    }
    std::error_code rm;
    if (std::filesystem::remove_all(it->path(), rm) > 0 && !rm) ++removed;
  }
  return removed;
}

std::uint64_t free_bytes(const std::string& path) {
  struct statvfs vfs {};
  if (::statvfs(folder_of(path).c_str(), &vfs) != 0) {
    return std::numeric_limits<std::uint64_t>::max();
  }
  return static_cast<std::uint64_t>(vfs.f_bavail) * vfs.f_frsize;
}

StagedOutputs::~StagedOutputs() {
  for (const Entry& e : entries_) {
    std::error_code ec;
    std::filesystem::remove_all(e.temp, ec);
  }
  // After the temporary folders inside them: a folder made for this command goes too (only if
  // still empty).
  for (const std::string& dir : created_) {
    std::error_code ec;
    std::filesystem::remove(dir, ec);
  }
}

std::string StagedOutputs::stage(const std::string& path) {
  check_writable(path);
  entries_.push_back({path, temp_path_for(path), false, {}});
  return entries_.back().temp;
}

std::string staged_folder_prefix(const std::string& dir) {
  return (std::filesystem::path(dir) / "frames").string();
}

std::string StagedOutputs::stage_folder(const StagedFolder& folder) {
  std::error_code ec;
  if (folder.create) {
    if (!std::filesystem::create_directory(folder.dir, ec) || ec) {
      throw FileError(folder.dir + ": cannot create the folder: " +
                      (ec ? ec.message() : std::string("it exists")));
    }
    created_.push_back(folder.dir);
  }
  const std::string temp = temp_path_for(staged_folder_prefix(folder.dir));
  if (!std::filesystem::create_directory(temp, ec) || ec) {
    throw FileError(folder.dir + ": cannot create a temporary folder: " + ec.message());
  }
  entries_.push_back({folder.dir, temp, true, folder});
  return temp;
}

namespace {

bool in_sequence(const std::string& name, const StagedFolder& f) {
  const std::size_t p = f.sequence_prefix.size(), s = f.sequence_suffix.size();
  if (name.size() <= p + s || name.compare(0, p, f.sequence_prefix) != 0 ||
      name.compare(name.size() - s, s, f.sequence_suffix) != 0) {
    return false;
  }
  return std::all_of(name.begin() + static_cast<std::ptrdiff_t>(p),
                     name.end() - static_cast<std::ptrdiff_t>(s),
                     [](char c) { return c >= '0' && c <= '9'; });
}

/// Removes the files of `folder`'s sequence in its target that are not in `kept`.
void remove_stale_sequence(const StagedFolder& folder, const std::vector<std::string>& kept) {
  if (folder.sequence_prefix.empty() && folder.sequence_suffix.empty()) return;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(folder.dir, ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (!in_sequence(name, folder) || std::find(kept.begin(), kept.end(), name) != kept.end()) {
      continue;
    }
    std::error_code rm;
    std::filesystem::remove(it->path(), rm);
  }
}

}  // namespace

std::string StagedOutputs::translate(std::string message) const {
  for (const Entry& e : entries_) {
    if (e.temp.empty()) continue;
    for (auto at = message.find(e.temp); at != std::string::npos; at = message.find(e.temp, at)) {
      message.replace(at, e.temp.size(), e.target);
      at += e.target.size();
    }
  }
  return message;
}

void StagedOutputs::write(const std::string& path, std::string_view data) {
  write_file_atomic(stage(path), data);
}

void StagedOutputs::commit() {
  for (const Entry& e : entries_) {
    std::error_code ec;
    if (!e.folder) {
      std::filesystem::rename(e.temp, e.target, ec);
      if (ec) throw FileError(e.target + ": cannot replace: " + ec.message());
      continue;
    }
    std::vector<std::string> moved;
    for (std::filesystem::directory_iterator it(e.temp, ec), end; !ec && it != end;
         it.increment(ec)) {
      std::error_code mv;
      std::filesystem::rename(it->path(), std::filesystem::path(e.target) / it->path().filename(),
                              mv);
      if (mv) throw FileError(e.target + ": cannot move a frame into place: " + mv.message());
      moved.push_back(it->path().filename().string());
    }
    if (ec) throw FileError(e.target + ": " + ec.message());
    remove_stale_sequence(e.sequence, moved);
  }
  created_.clear();  // committed: the folders stay
  // Renamed files are gone from their temporary names; the destructor removes the folders.
  for (Entry& e : entries_) {
    if (!e.folder) e.temp.clear();
  }
  std::erase_if(entries_, [](const Entry& e) { return e.temp.empty(); });
}

}  // namespace multinav

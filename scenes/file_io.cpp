#include "scenes/file_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace multinav {
namespace {

std::string folder_of(const std::string& path) {
  const std::filesystem::path p(path);
  const auto parent = p.parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

}  // namespace

std::string read_text_file(const std::string& path, std::size_t max_bytes) {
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

void check_writable(const std::string& path) {
  if (path.empty()) throw FileError("output path is empty");
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    throw FileError(path + ": is a directory, expected a file name");
  }
  const std::string folder = folder_of(path);
  if (::stat(folder.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    throw FileError(path + ": folder " + folder + " does not exist");
  }
  if (::access(folder.c_str(), W_OK) != 0) {
    throw FileError(path + ": folder " + folder + " is not writable");
  }
}

void write_file_atomic(const std::string& path, std::string_view data) {
  check_writable(path);
  // Unique within the process and across processes: pid plus a counter.
  static std::atomic<unsigned> counter{0};
  const std::string tmp =
      path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter.fetch_add(1));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw FileError(path + ": cannot create temporary file: " + std::strerror(errno));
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

}  // namespace multinav

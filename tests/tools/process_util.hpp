// Helpers of the end-to-end tests that run the built `multinav` binary: a temporary folder, a
// child process with captured output, and a snapshot of a folder's files to prove that a failed
// command created or changed nothing.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace multinav::test {

namespace fs = std::filesystem;

/// A fresh folder under the system's temporary folder, removed (with its content) at the end.
class ProcessTempDir {
 public:
  ProcessTempDir() {
    std::string pattern = (fs::temp_directory_path() / "multinav-tools-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~ProcessTempDir() {
    std::error_code ec;
    // Folders a test made read-only must be writable again to be removed.
    for (auto it = fs::recursive_directory_iterator(path_, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (it->is_directory(ec)) fs::permissions(it->path(), fs::perms::owner_all, ec);
    }
    fs::remove_all(path_, ec);
  }
  ProcessTempDir(const ProcessTempDir&) = delete;
  ProcessTempDir& operator=(const ProcessTempDir&) = delete;

  const fs::path& path() const { return path_; }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

inline std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

inline void write_all(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

struct ProcessResult {
  /// Exit status, or 128 + signal number when the child was killed by a signal.
  int status = -1;
  std::string out, err;
};

struct ProcessOptions {
  /// Working folder of the child ("" = the test's).
  std::string cwd;
  /// Address-space limit of the child [bytes] (0: none): proves that an input is rejected without
  /// allocating more. Not usable under AddressSanitizer, which reserves terabytes of shadow.
  std::size_t address_space_limit = 0;
  /// Largest file the child may write [bytes] (0: none), SIGXFSZ ignored so that a write beyond
  /// it fails with EFBIG: a full disk, without filling one.
  std::size_t file_size_limit = 0;
};

/// Starts `argv` (argv[0] is the program's path) with stdout and stderr going to the given files.
/// Returns the child's pid.
inline pid_t spawn(const std::vector<std::string>& argv, const std::string& out_path,
                   const std::string& err_path, const ProcessOptions& options = {}) {
  std::vector<char*> cargv;
  for (const std::string& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    // Child: only async-signal-safe calls until exec.
    const int out = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out < 0 || err < 0) ::_exit(120);
    ::dup2(out, STDOUT_FILENO);
    ::dup2(err, STDERR_FILENO);
    if (!options.cwd.empty() && ::chdir(options.cwd.c_str()) != 0) ::_exit(121);
    if (options.address_space_limit > 0) {
      struct rlimit lim {};
      lim.rlim_cur = lim.rlim_max = options.address_space_limit;
      ::setrlimit(RLIMIT_AS, &lim);
    }
    if (options.file_size_limit > 0) {
      ::signal(SIGXFSZ, SIG_IGN);
      struct rlimit lim {};
      lim.rlim_cur = lim.rlim_max = options.file_size_limit;
      ::setrlimit(RLIMIT_FSIZE, &lim);
    }
    ::execv(cargv[0], cargv.data());
    ::_exit(122);
  }
  return pid;
}

/// Waits for `pid`; returns its exit status, or 128 + signal.
inline int wait_status(pid_t pid) {
  int wstatus = 0;
  while (::waitpid(pid, &wstatus, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error("waitpid failed");
  }
  if (WIFEXITED(wstatus)) return WEXITSTATUS(wstatus);
  if (WIFSIGNALED(wstatus)) return 128 + WTERMSIG(wstatus);
  return -1;
}

/// Runs `argv` to completion with its output captured in `capture_dir` (outside the folder the
/// test snapshots).
inline ProcessResult run_process(const std::vector<std::string>& argv, const fs::path& capture_dir,
                                 const ProcessOptions& options = {}) {
  const std::string out = (capture_dir / "stdout.txt").string();
  const std::string err = (capture_dir / "stderr.txt").string();
  ProcessResult r;
  r.status = wait_status(spawn(argv, out, err, options));
  r.out = read_all(out);
  r.err = read_all(err);
  return r;
}

/// Every file under `root` (relative path -> size and modification time and, for files up to
/// 1 MB, the content): two snapshots are equal only if nothing was created, removed or changed.
inline std::map<std::string, std::string> snapshot(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    const std::string rel = fs::relative(entry.path(), root).string();
    struct stat st {};
    if (::lstat(entry.path().c_str(), &st) != 0) continue;
    std::string sig = std::to_string(st.st_mode) + ":" + std::to_string(st.st_size) + ":" +
                      std::to_string(st.st_mtim.tv_sec) + "." + std::to_string(st.st_mtim.tv_nsec);
    if (S_ISREG(st.st_mode) && st.st_size <= (1 << 20)) sig += ":" + read_all(entry.path());
    files[rel] = sig;
  }
  return files;
}

}  // namespace multinav::test

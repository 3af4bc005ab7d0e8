// read_text_file, write_file_atomic, check_writable: errors name the file, failures leave nothing.
#include "scenes/foundation/file_io.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <set>
#include <string>

#include "tests/scenes/scene_test_util.hpp"  // test::TempDir

namespace multinav {
namespace {

namespace fs = std::filesystem;

std::set<std::string> entries(const fs::path& folder) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) {
    names.insert(entry.path().filename().string());
  }
  return names;
}

/// Runs `f`, expects a FileError whose message contains `fragment`.
template <typename F>
void expect_file_error(F f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "expected FileError";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(FileIo, WriteThenReadBack) {
  test::TempDir dir;
  const std::string path = dir.file("out.json");
  const std::string data = std::string("line 1\nbinary \0 byte\n", 21) + std::string(100000, 'x');
  write_file_atomic(path, data);
  EXPECT_EQ(read_text_file(path, data.size()), data);
  write_file_atomic(path, "replaced");
  EXPECT_EQ(read_text_file(path, 100), "replaced");
  write_file_atomic(path, "");
  EXPECT_EQ(read_text_file(path, 0), "");
  EXPECT_EQ(entries(dir.path()), std::set<std::string>{"out.json"});  // no temporary left
}

TEST(FileIo, ReadErrorsNameTheFile) {
  test::TempDir dir;
  const std::string missing = dir.file("missing.json");
  expect_file_error([&] { read_text_file(missing, 100); }, missing);
  expect_file_error([&] { read_text_file(dir.path().string(), 100); }, "directory");
  const std::string big = dir.file("big.txt");
  write_file_atomic(big, std::string(101, 'b'));
  expect_file_error([&] { read_text_file(big, 100); }, "limit");
  EXPECT_EQ(read_text_file(big, 101).size(), 101u);
}

TEST(FileIo, MissingFolderLeavesNothingBehind) {
  test::TempDir dir;
  const std::string path = dir.file("no-such-folder/out.json");
  expect_file_error([&] { write_file_atomic(path, "data"); }, "does not exist");
  expect_file_error([&] { check_writable(path); }, "does not exist");
  EXPECT_TRUE(entries(dir.path()).empty());
}

TEST(FileIo, DirectoryAsFileLeavesNothingBehind) {
  test::TempDir dir;
  const fs::path target = dir.path() / "a-folder";
  fs::create_directory(target);
  expect_file_error([&] { write_file_atomic(target.string(), "data"); }, "is a directory");
  expect_file_error([&] { check_writable(target.string()); }, "is a directory");
  EXPECT_EQ(entries(dir.path()), std::set<std::string>{"a-folder"});
  EXPECT_TRUE(entries(target).empty());
}

/// Outcome of writing into a read-only folder, as an exit code (fork-friendly): 0 when both
/// write_file_atomic and check_writable threw FileError saying "not writable".
int try_write_into_locked_folder(const std::string& path) {
  int failures = 0;
  for (int which = 0; which < 2; ++which) {
    try {
      if (which == 0) write_file_atomic(path, "data");
      if (which == 1) check_writable(path);
      ++failures;
    } catch (const FileError& e) {
      if (std::string(e.what()).find("not writable") == std::string::npos) ++failures;
    }
  }
  return failures;
}

TEST(FileIo, UnwritableFolderLeavesNothingBehind) {
  test::TempDir dir;
  ::chmod(dir.path().c_str(), 0755);
  const fs::path locked = dir.path() / "locked";
  fs::create_directory(locked);
  ::chmod(locked.c_str(), 0555);
  const std::string path = (locked / "out.json").string();
  if (::geteuid() != 0) {
    EXPECT_EQ(try_write_into_locked_folder(path), 0);
  } else {
    // Permissions do not bind the superuser: try as an unprivileged user in a child process.
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      constexpr uid_t kNobody = 65534;
      if (::setgid(kNobody) != 0 || ::setuid(kNobody) != 0) ::_exit(100);
      ::_exit(try_write_into_locked_folder(path));
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0) << "100: could not drop privileges; else failed checks";
  }
  EXPECT_TRUE(entries(locked).empty());
  ::chmod(locked.c_str(), 0755);
}

TEST(FileIo, CheckWritableCreatesNothing) {
  test::TempDir dir;
  EXPECT_NO_THROW(check_writable(dir.file("later.json")));
  EXPECT_TRUE(entries(dir.path()).empty());
  expect_file_error([] { check_writable(""); }, "empty");
}

}  // namespace
}  // namespace multinav

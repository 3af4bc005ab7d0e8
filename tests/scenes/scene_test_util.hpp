// Helpers shared by the scenes tests.
#pragma once

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <functional>
#include <initializer_list>
#include <string>
#include <string_view>

#include "scenes/scene.hpp"

namespace multinav::test {

/// Runs `f`, expects a SceneError whose message contains every fragment, and returns the message.
inline std::string expect_scene_error(const std::function<void()>& f,
                                      std::initializer_list<std::string_view> fragments) {
  try {
    f();
  } catch (const SceneError& e) {
    const std::string message = e.what();
    for (std::string_view fragment : fragments) {
      EXPECT_NE(message.find(fragment), std::string::npos)
          << "message lacks \"" << fragment << "\": " << message;
    }
    return message;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected SceneError, got another exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected SceneError, nothing was thrown";
  return {};
}

/// EXPECT_SCENE_ERROR(statement, "fragment", ...): the trace names the failing statement.
#define EXPECT_SCENE_ERROR(statement, ...)                                   \
  do {                                                                       \
    SCOPED_TRACE(#statement);                                                \
    ::multinav::test::expect_scene_error([&] { statement; }, {__VA_ARGS__}); \
  } while (0)

/// Field-by-field comparison, so a failure says which field of which robot differs.
inline void expect_same_scene(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.arena_w, b.arena_w);
  EXPECT_EQ(a.arena_h, b.arena_h);
  EXPECT_EQ(a.params, b.params);
  ASSERT_EQ(a.robots.size(), b.robots.size());
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    SCOPED_TRACE("robot index " + std::to_string(i));
    const RobotSpec& ra = a.robots[i];
    const RobotSpec& rb = b.robots[i];
    EXPECT_EQ(ra.id, rb.id);
    EXPECT_EQ(ra.start.x(), rb.start.x());
    EXPECT_EQ(ra.start.y(), rb.start.y());
    EXPECT_EQ(ra.goal.x(), rb.goal.x());
    EXPECT_EQ(ra.goal.y(), rb.goal.y());
    EXPECT_EQ(ra.heading_deg, rb.heading_deg);
    EXPECT_EQ(ra.speed, rb.speed);
  }
}

/// A fresh folder under the system temporary folder, removed with everything in it at the end.
class TempDir {
 public:
  TempDir() {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "multinav-scenes-test-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace multinav::test

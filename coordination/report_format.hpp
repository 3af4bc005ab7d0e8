// The run report's format name and the vocabulary its writer (coordination/report.cpp) and its
// reader (render/report_view.cpp) share. A header with no dependencies, so the reader, which must
// not link the coordination library, spells the format the same way as the writer.
#pragma once

#include <array>
#include <optional>
#include <string_view>

namespace multinav {

/// The "format" member of every report (docs/report-format.md).
inline constexpr const char* kReportFormat = "multinav-report/1";

/// A robot's role in one decision.
enum class Role {
  free,     ///< planned with its planner, not in a mutual conflict
  zero,     ///< in a conflict, kept its planner's output (zero coordination)
  partial,  ///< yielded: heading from partial coordination, planner's acceleration kept
};

/// The roles' names in reports, in the enum's order.
inline constexpr std::array<std::string_view, 3> kRoleNames{"free", "zero", "partial"};
/// What each role means, in words, in the enum's order (the drawings' legends, the viewer).
inline constexpr std::array<std::string_view, 3> kRoleMeanings{"not in a conflict",
                                                               "keeps its plan", "yields"};

/// The role a report names `name`, if any.
inline std::optional<Role> parse_role_name(std::string_view name) {
  for (std::size_t i = 0; i < kRoleNames.size(); ++i) {
    if (kRoleNames[i] == name) return static_cast<Role>(i);
  }
  return std::nullopt;
}

}  // namespace multinav

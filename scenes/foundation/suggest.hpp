// "Did you mean": the closest of a set of names to a mistyped one, for every place a name is looked
// up (scene parameters, the command line's subcommands and options).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace multinav {

/// Levenshtein distance (insertions, deletions, substitutions); names are short.
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate closest to `name` when it looks like a typo of it (at most 2 edits, or a third of
/// the candidate's length, or `name` is a prefix of it); empty when none does.
std::string closest_name(std::string_view name, const std::vector<std::string_view>& candidates);

/// "; did you mean \"X\"?" for the closest_name X, or empty.
std::string did_you_mean(std::string_view name, const std::vector<std::string_view>& candidates);

}  // namespace multinav

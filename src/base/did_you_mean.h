#pragma once
// "Did you mean ...?" for a name that names nothing (a study variable's path, a metric
// pointer): the closest of the names that exist, by edit distance.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace halfcar {

// Levenshtein distance: insertions, deletions and substitutions of one byte each.
size_t EditDistance(std::string_view a, std::string_view b);

// The candidate closest to `name`, if one is close enough to be what was meant: at most a
// quarter of the name's length away (at least 2 edits allowed); the first of equally close
// ones. Never `name` itself.
std::optional<std::string> ClosestName(std::string_view name,
                                       const std::vector<std::string>& candidates);

// "did you mean \"X\"?" with the closest candidate, or "" if none is close.
std::string DidYouMean(std::string_view name, const std::vector<std::string>& candidates);

}  // namespace halfcar

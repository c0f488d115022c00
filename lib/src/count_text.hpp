#pragma once
// Counts as people read them in messages: 6,000,000,000. The one helper
// for it: the core and its readers, the assimp and CGAL components and the
// dec program (apps/) all include this internal header.

#include <string>

namespace dec::detail {

inline std::string with_commas(long long count) {
  std::string digits = std::to_string(count);
  const int first = digits[0] == '-' ? 1 : 0;
  for (int at = static_cast<int>(digits.size()) - 3; at > first; at -= 3) digits.insert(static_cast<std::size_t>(at), ",");
  return digits;
}

}  // namespace dec::detail

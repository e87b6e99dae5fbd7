#pragma once
// A number as the shortest text that reads back as the same double (0.25, 97.5,
// 0.16666666666666666): for messages and metadata, where printf's fixed digits would
// either round a value away or pad it.
#include <charconv>
#include <string>

namespace vkservo {

inline std::string shortest_text(double value) {
  char digits[32];
  const auto end = std::to_chars(digits, digits + sizeof digits, value).ptr;
  return std::string(digits, end);
}

}  // namespace vkservo

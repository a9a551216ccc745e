#pragma once
// The shortest text that reads back to exactly the same double: what frames, indexes and
// messages print, so a message quotes the value the user wrote and a file loses no bit.
#include <charconv>
#include <string>

namespace drumdem {

inline std::string exact_text(double v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

}  // namespace drumdem

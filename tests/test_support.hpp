#pragma once
// Small helpers shared by the test suites.
#include <string>

inline bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

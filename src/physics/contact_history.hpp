#pragma once
// The state contacts carry from one step to the next (the springs of static friction and
// rolling resistance), detached from the kernel so that a checkpoint can hold it: the grain
// pairs whose state is not zero, in canonical order (first < second, by first then second),
// with their numbers, and every grain's contact with the wall. Empty for a law without state.
#include <cstdint>
#include <string>
#include <vector>

namespace drumdem {

struct ContactHistory {
  std::vector<std::string> fields;          // the numbers of one contact's state, in order
  std::vector<std::int64_t> first, second;  // the pairs
  std::vector<double> pair_values;          // fields.size() per pair, pair after pair
  std::vector<double> wall_values;          // fields.size() per grain, grain after grain (or none)

  std::size_t pairs() const { return first.size(); }
  bool empty() const { return first.empty() && wall_values.empty(); }
};

}  // namespace drumdem

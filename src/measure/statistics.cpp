#include "measure/statistics.hpp"

#include <algorithm>
#include <cmath>

namespace drumdem {

double mean(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

double standard_deviation(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = mean(v);
  double sum = 0;
  for (double x : v) sum += (x - m) * (x - m);
  return std::sqrt(sum / static_cast<double>(v.size() - 1));
}

std::optional<double> block_standard_error(const std::vector<double>& v, int blocks) {
  if (v.size() < 2) return std::nullopt;
  const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(blocks), v.size());
  std::vector<double> means;
  for (std::size_t b = 0; b < n; ++b) {
    const std::size_t begin = b * v.size() / n, end = (b + 1) * v.size() / n;
    means.push_back(
        mean(std::vector<double>(v.begin() + static_cast<long>(begin), v.begin() + static_cast<long>(end))));
  }
  return standard_deviation(means) / std::sqrt(static_cast<double>(n));
}

}  // namespace drumdem

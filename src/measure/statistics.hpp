#pragma once
// Statistics over frames. Successive frames of a drum are correlated, so the uncertainty of a
// mean over frames is estimated by block averaging (Flyvbjerg & Petersen 1989): the frames are
// cut into 5 consecutive blocks (fewer frames: one block per frame), and the standard error is
// the standard deviation of the block means over sqrt(number of blocks).
#include <optional>
#include <vector>

namespace drumdem {

double mean(const std::vector<double>& v);
double standard_deviation(const std::vector<double>& v);  // sample (n - 1)
// None with fewer than 2 values.
std::optional<double> block_standard_error(const std::vector<double>& v, int blocks = 5);

}  // namespace drumdem

#include "verification/convergence.hpp"

#include <algorithm>
#include <cmath>

#include <gsl/gsl_fit.h>

namespace drumdem {

OrderFit fit_order(const std::vector<double>& dt, const std::vector<double>& error, double floor, int skip_coarse) {
  OrderFit fit;
  const int n = static_cast<int>(dt.size());
  if (static_cast<int>(error.size()) != n) return fit;
  for (int k = 0; k + 1 < n; ++k)
    fit.pairwise.push_back(
        error[k] > 0 && error[k + 1] > 0 ? std::log(error[k] / error[k + 1]) / std::log(dt[k] / dt[k + 1]) : NAN);
  // The window: from skip_coarse to the last point above the floor. A NaN (or infinite)
  // error anywhere gives no fit: "error[k] > floor" is false for a NaN and would otherwise end
  // the window quietly, leaving a fit over the points before it.
  fit.first = std::min(skip_coarse, n - 1);
  fit.last = fit.first - 1;
  for (int k = 0; k < n; ++k)
    if (!std::isfinite(error[k])) return fit;
  for (int k = fit.first; k < n && error[k] > floor; ++k) fit.last = k;
  if (!fit.valid()) return fit;
  std::vector<double> lx, ly;
  for (int k = fit.first; k <= fit.last; ++k) {
    lx.push_back(std::log(dt[k]));
    ly.push_back(std::log(error[k]));
  }
  double c0, c1, cov00, cov01, cov11, sumsq;
  gsl_fit_linear(lx.data(), 1, ly.data(), 1, lx.size(), &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
  fit.order = c1;
  // gsl_fit_linear's covariance assumes unit weights: scale by the residual variance.
  const double dof = static_cast<double>(lx.size()) - 2.0;
  fit.order_stderr = dof > 0 ? std::sqrt(cov11 * sumsq / dof) : 0.0;
  return fit;
}

}  // namespace drumdem

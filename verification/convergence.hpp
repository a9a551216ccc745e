#pragma once
// Observed order of convergence from errors over a ladder of step sizes: the least-squares
// slope of log(error) against log(dt) over a fit window, and the pairwise orders
// log2(e_k / e_{k+1}) between successive halvings (the measures DiffEqDevTools and the
// SUNDIALS examples report).
#include <vector>

namespace drumdem {

struct OrderFit {
  double order = 0;              // least-squares slope over the window
  double order_stderr = 0;       // its standard error
  int first = 0, last = -1;      // fit window: indices into the ladder (inclusive)
  std::vector<double> pairwise;  // size n-1
  bool valid() const { return last - first >= 1; }
};

// Errors at or below floor (round-off) end the window, the points before `skip_coarse`
// (pre-asymptotic) are left out of it; a NaN or infinite error anywhere, or fewer errors than
// steps, gives no fit (valid() false).
OrderFit fit_order(const std::vector<double>& dt, const std::vector<double>& error, double floor = 1e-13,
                   int skip_coarse = 1);

}  // namespace drumdem

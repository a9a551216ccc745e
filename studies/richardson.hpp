#pragma once
// How far a measured quantity is from its converged value, from a refinement ladder (a timestep
// or a stiffness refined at least three times): Richardson extrapolation with an observed order
// and Roache's grid convergence index (Celik et al. 2008, J. Fluids Eng. 130, 078001; Roache
// 1998; ASME V&V 20-2009), in the forms of VERIFICATION-NOTES.md, made robust for observables
// that carry statistical noise (a chaotic flow's angles): a weighted least-squares fit of
// f(h) = f0 + C h^p to every level gives p, f0 and their uncertainties together, and the
// three-level formulas of the finest levels give the GCI. A ladder whose differences are below
// their noise, alternate in sign or grow as h shrinks is said to be so, not fitted.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace drumdem {

struct LadderLevel {
  double h = 0;      // the refined parameter (dt, delta_max, ...), > 0
  double value = 0;  // the observable measured there
  // Its standard uncertainty (1 sigma): 0 for a deterministic value; NaN for a value that has
  // noise but no estimate of it (a drum's plug depth, say: one number per run), which the fit then
  // takes from the levels' scatter, and cannot when three levels determine it exactly.
  double uncertainty = 0;
};

// The uncertainty of a difference of two values, from the parts that are known (a NaN is one not
// known); NaN only when neither is.
double combined_uncertainty(double a, double b);

enum class ConvergenceVerdict {
  converging,       // monotone, resolved above the noise, fitted
  oscillatory,      // successive differences change sign: no order can be fitted
  divergent,        // differences grow as h shrinks (a fitted order <= 0)
  noise_dominated,  // fewer than two differences above twice their uncertainty
  too_few_levels,   // under three levels
};
std::string_view to_string(ConvergenceVerdict verdict);

struct ConvergenceEstimate {
  ConvergenceVerdict verdict = ConvergenceVerdict::too_few_levels;
  std::string explanation;  // one sentence for a report: why this verdict
  int levels = 0;           // in the ladder
  int levels_used = 0;      // by the fit: the finest ones, those in the asymptotic range
  // Set when converging. The uncertainties are NaN when nothing gives them: levels with unknown
  // uncertainties that determine the fit exactly.
  double order = 0, order_uncertainty = 0;  // p and its standard uncertainty
  // f0 = f(h -> 0) and its standard uncertainty: the statistical one, from the levels' noise. What
  // the fitted form itself may miss (higher powers) is what the GCI bounds.
  double limit = 0, limit_uncertainty = 0;
  double coefficient = 0;             // C, in f(h) = f0 + C h^p
  double chi2_per_dof = 0;            // of the weighted fit; 0 when it is exactly determined
  bool uncertainties_scaled = false;  // chi2/dof > 1: the fit's uncertainties scaled by sqrt(chi2/dof)
  // The grid convergence index of the finest level: Fs |f1 - f2| / (r21^p - 1), in the
  // observable's unit, with Fs = 1.25 when the ladder is in its asymptotic range, 3 otherwise.
  double gci_fine = 0;
  double safety_factor = 3;
  // Each successive difference is the one below it times r^p, within twice its uncertainty or
  // 10 %, whichever is larger, and the order is known to a quarter of itself or better.
  bool asymptotic = false;

  bool fitted() const { return verdict == ConvergenceVerdict::converging; }
  // For a fitted estimate: the order is known to a quarter of itself or better (false when it has
  // no error bar, NaN). Below that the levels do not agree on an order: the fit is not called
  // asymptotic (Fs = 3), and no dt is predicted from it; its limit and GCI are still given.
  bool order_resolved() const { return order_uncertainty <= 0.25 * order; }
  // The GCI of `fine` as the finest level of a ladder whose next level is `coarse`:
  // Fs |f(coarse) - f(fine)| / (r^p - 1), r = h(coarse) / h(fine). gci_fine is that for the two
  // finest levels.
  double gci_between(const LadderLevel& fine, const LadderLevel& coarse) const;
  // f(h) - f0 by the fit.
  double error_at(double h) const;
  // The largest h whose fitted |f(h) - f0| is at most tolerance.
  std::optional<double> h_for_error(double tolerance) const;
};

// The levels in any order (sorted here, finest first); three at least, h all distinct. The fit
// uses the finest levels that are in the asymptotic range (three at least): levels_used.
ConvergenceEstimate estimate_convergence(std::vector<LadderLevel> levels);

}  // namespace drumdem

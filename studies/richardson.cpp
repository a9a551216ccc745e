#include "studies/richardson.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_multifit_nlinear.h>

namespace drumdem {

std::string_view to_string(ConvergenceVerdict verdict) {
  switch (verdict) {
    case ConvergenceVerdict::converging:
      return "converging";
    case ConvergenceVerdict::oscillatory:
      return "oscillatory";
    case ConvergenceVerdict::divergent:
      return "divergent";
    case ConvergenceVerdict::noise_dominated:
      return "noise-dominated";
    case ConvergenceVerdict::too_few_levels:
      return "too few levels";
  }
  return "unknown";
}

double ConvergenceEstimate::gci_between(const LadderLevel& fine, const LadderLevel& coarse) const {
  return safety_factor * std::abs(coarse.value - fine.value) / (std::pow(coarse.h / fine.h, order) - 1.0);
}

double ConvergenceEstimate::error_at(double h) const { return fitted() ? coefficient * std::pow(h, order) : NAN; }

std::optional<double> ConvergenceEstimate::h_for_error(double tolerance) const {
  if (!fitted() || coefficient == 0 || tolerance <= 0) return std::nullopt;
  return std::pow(tolerance / std::abs(coefficient), 1.0 / order);
}

double combined_uncertainty(double a, double b) {
  if (std::isnan(a) && std::isnan(b)) return NAN;
  return std::hypot(std::isnan(a) ? 0.0 : a, std::isnan(b) ? 0.0 : b);
}

namespace {

// The fit works in x = h / h_finest and g = (f - f_finest) / scale, so that its three
// parameters (g0, c, p) are of order one whatever the units.
struct FitData {
  std::vector<double> x, g, weight;  // weight = 1/sigma (1 when the levels carry no uncertainty)
};

int residuals(const gsl_vector* params, void* data, gsl_vector* r) {
  const auto& d = *static_cast<FitData*>(data);
  const double g0 = gsl_vector_get(params, 0), c = gsl_vector_get(params, 1), p = gsl_vector_get(params, 2);
  for (std::size_t i = 0; i < d.x.size(); ++i)
    gsl_vector_set(r, i, d.weight[i] * (g0 + c * std::pow(d.x[i], p) - d.g[i]));
  return GSL_SUCCESS;
}

int jacobian(const gsl_vector* params, void* data, gsl_matrix* J) {
  const auto& d = *static_cast<FitData*>(data);
  const double c = gsl_vector_get(params, 1), p = gsl_vector_get(params, 2);
  for (std::size_t i = 0; i < d.x.size(); ++i) {
    const double xp = std::pow(d.x[i], p);
    gsl_matrix_set(J, i, 0, d.weight[i]);
    gsl_matrix_set(J, i, 1, d.weight[i] * xp);
    gsl_matrix_set(J, i, 2, d.weight[i] * c * xp * std::log(d.x[i]));
  }
  return GSL_SUCCESS;
}

struct Fit {
  bool ok = false;
  double g0 = 0, c = 0, p = 0;
  double var_g0 = 0, var_p = 0;
  double chi2 = 0;
};

Fit fit_power_law(const FitData& data, double p_start, double c_start) {
  const std::size_t n = data.x.size();
  gsl_multifit_nlinear_fdf fdf;
  fdf.f = residuals;
  fdf.df = jacobian;
  fdf.fvv = nullptr;
  fdf.n = n;
  fdf.p = 3;
  fdf.params = const_cast<FitData*>(&data);
  gsl_multifit_nlinear_parameters parameters = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_workspace* w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &parameters, n, 3);
  gsl_vector* start = gsl_vector_alloc(3);
  gsl_vector_set(start, 0, data.g[0] - c_start);  // g(x = 1) = g0 + c
  gsl_vector_set(start, 1, c_start);
  gsl_vector_set(start, 2, p_start);
  gsl_multifit_nlinear_init(start, &fdf, w);
  int info = 0;
  const int status = gsl_multifit_nlinear_driver(500, 1e-12, 1e-12, 1e-12, nullptr, nullptr, &info, w);
  Fit fit;
  fit.g0 = gsl_vector_get(w->x, 0);
  fit.c = gsl_vector_get(w->x, 1);
  fit.p = gsl_vector_get(w->x, 2);
  gsl_matrix* covariance = gsl_matrix_alloc(3, 3);
  gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 0.0, covariance);
  fit.var_g0 = gsl_matrix_get(covariance, 0, 0);
  fit.var_p = gsl_matrix_get(covariance, 2, 2);
  gsl_blas_ddot(w->f, w->f, &fit.chi2);
  // Started on an exact solution (a noiseless ladder whose order the start guessed exactly), the
  // driver finds no step that lowers the residual and runs to its iteration limit: a fit whose
  // every residual is at round-off of the scaled data (of order one) is kept all the same.
  bool at_round_off = true;
  for (std::size_t i = 0; i < n; ++i)
    at_round_off = at_round_off && std::abs(fit.g0 + fit.c * std::pow(data.x[i], fit.p) - data.g[i]) <= 1e-12;
  fit.ok = (status == GSL_SUCCESS || at_round_off) && std::isfinite(fit.g0) && std::isfinite(fit.c) &&
           std::isfinite(fit.p) && std::isfinite(fit.var_p);
  gsl_matrix_free(covariance);
  gsl_vector_free(start);
  gsl_multifit_nlinear_free(w);
  return fit;
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

// What the tests of resolution take as the noise of the difference of levels k and k+1: an
// unknown uncertainty counts for none.
double difference_noise(const std::vector<LadderLevel>& levels, std::size_t k) {
  const double u = combined_uncertainty(levels[k].uncertainty, levels[k + 1].uncertainty);
  return std::isnan(u) ? 0.0 : u;
}

// Fits f0 + C h^p to the levels (finest first, resolved, monotone: checked by the caller) and
// judges whether they are in the asymptotic range.
ConvergenceEstimate fit_finest(const std::vector<LadderLevel>& levels) {
  ConvergenceEstimate e;
  const std::size_t n = levels.size();
  e.levels = e.levels_used = static_cast<int>(n);
  std::vector<double> difference(n - 1), noise(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    difference[k] = levels[k + 1].value - levels[k].value;
    noise[k] = difference_noise(levels, k);
  }
  // The fit, in scaled variables; started from the constant-ratio three-level order of the two
  // coarsest differences in a row of one sign.
  FitData data;
  const double h1 = levels[0].h, f1 = levels[0].value;
  double scale = 0;
  for (double d : difference) scale = std::max(scale, std::abs(d));
  const bool weighted = std::all_of(levels.begin(), levels.end(), [](const auto& l) { return l.uncertainty > 0; });
  for (const auto& l : levels) {
    data.x.push_back(l.h / h1);
    data.g.push_back((l.value - f1) / scale);
    data.weight.push_back(weighted ? scale / l.uncertainty : 1.0);
  }
  double p_start = 1.0;
  for (std::size_t k = n - 2; k >= 1; --k) {
    if (difference[k] != 0 && difference[k - 1] != 0 && difference[k] / difference[k - 1] > 0) {
      p_start = std::log(difference[k] / difference[k - 1]) / std::log(levels[k + 1].h / levels[k].h);
      break;
    }
  }
  if (!(p_start > 0.05)) p_start = 0.5;
  const double c_start = (data.g[n - 1] - data.g[0]) / (std::pow(data.x[n - 1], p_start) - 1.0);
  const Fit fit = fit_power_law(data, std::min(p_start, 4.0), c_start);
  if (!fit.ok || !(fit.p > 0)) {
    e.verdict = ConvergenceVerdict::divergent;
    e.explanation = fit.ok ? "the fitted order is " + number(fit.p) + " <= 0: the differences grow as h shrinks"
                           : "the fit of f0 + C h^p did not converge: the differences grow as h shrinks or are erratic";
    return e;
  }
  const int dof = static_cast<int>(n) - 3;
  // With weights the residuals are in units of sigma; without, the scatter is the only scale.
  double variance_scale = 1.0;
  if (dof > 0) {
    e.chi2_per_dof = fit.chi2 / dof;
    if (!weighted || e.chi2_per_dof > 1.0) {
      variance_scale = e.chi2_per_dof;
      e.uncertainties_scaled = weighted;
    }
  } else if (!weighted) {
    // Exactly determined: a deterministic ladder has no statistical uncertainty; a noisy one
    // without estimates has no way to tell it.
    const bool unknown =
        std::any_of(levels.begin(), levels.end(), [](const auto& l) { return std::isnan(l.uncertainty); });
    variance_scale = unknown ? NAN : 0.0;
  }
  e.verdict = ConvergenceVerdict::converging;
  e.order = fit.p;
  e.order_uncertainty = std::sqrt(fit.var_p * variance_scale);
  e.limit = f1 + scale * fit.g0;
  e.limit_uncertainty = scale * std::sqrt(fit.var_g0 * variance_scale);
  e.coefficient = scale * fit.c / std::pow(h1, fit.p);

  // Asymptotic range: each difference is the next finer one times r^p (for a constant ratio r),
  // within twice the uncertainty of that prediction or 10 % of it, whichever is larger (a
  // deterministic ladder has no uncertainty, and higher-order terms a few percent in size are
  // what "approximately" means in Celik et al.'s GCI32 ~ r^p GCI21).
  e.asymptotic = true;
  for (std::size_t k = 0; k + 2 < n; ++k) {
    const double r = levels[k + 1].h / levels[k].h, r2 = levels[k + 2].h / levels[k + 1].h;
    // Constant ratio: the difference k+1 over the difference k is r^p; in general
    // (r2^p - 1) r^p / (r^p - 1), from f0 + C h^p.
    const double rp = std::pow(r, e.order);
    const double predicted = difference[k] * (std::pow(r2, e.order) - 1.0) * rp / (rp - 1.0);
    const double allowed = 2.0 * std::hypot(noise[k + 1], noise[k] * std::abs(predicted / difference[k]));
    if (std::abs(difference[k + 1] - predicted) > std::max(allowed, 0.1 * std::abs(predicted))) e.asymptotic = false;
  }
  if (!e.order_resolved()) e.asymptotic = false;
  e.safety_factor = e.asymptotic ? 1.25 : 3.0;
  e.gci_fine = e.gci_between(levels[0], levels[1]);
  std::ostringstream why;
  why << "order " << number(e.order)
      << (std::isnan(e.order_uncertainty) ? std::string() : " +- " + number(e.order_uncertainty)) << " fitted to " << n
      << " levels"
      << (e.asymptotic ? ", in the asymptotic range (Fs = 1.25)"
          : std::isnan(e.order_uncertainty)
              ? ", exactly, by levels without uncertainties: no error bar, and no asymptotic range shown (Fs = 3)"
          : !e.order_resolved() ? ", the order known to no better than a quarter of itself (Fs = 3)"
                                : ", not shown to be in the asymptotic range (Fs = 3)");
  if (e.uncertainties_scaled) why << "; uncertainties scaled by sqrt(chi2/dof) = " << number(std::sqrt(e.chi2_per_dof));
  e.explanation = why.str();
  return e;
}

}  // namespace

ConvergenceEstimate estimate_convergence(std::vector<LadderLevel> levels) {
  std::sort(levels.begin(), levels.end(), [](const auto& a, const auto& b) { return a.h < b.h; });
  ConvergenceEstimate e;
  e.levels = static_cast<int>(levels.size());
  if (levels.size() < 3) {
    e.explanation = "a ladder of " + std::to_string(levels.size()) + " level(s); the order needs at least three";
    return e;
  }
  // Successive differences, finest first, and the noise they carry.
  const std::size_t n = levels.size();
  std::vector<double> difference(n - 1), noise(n - 1);
  int resolved = 0;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    difference[k] = levels[k + 1].value - levels[k].value;
    noise[k] = difference_noise(levels, k);
    resolved += std::abs(difference[k]) > 2 * noise[k];
  }
  if (resolved < 2) {
    e.verdict = ConvergenceVerdict::noise_dominated;
    e.explanation = std::to_string(resolved) + " of " + std::to_string(n - 1) +
                    " successive differences exceed twice their uncertainty: the ladder cannot tell an order "
                    "(more seeds, longer runs or coarser levels would)";
    return e;
  }
  // Oscillatory: resolved differences of both signs.
  bool positive = false, negative = false;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    if (std::abs(difference[k]) <= 2 * noise[k]) continue;
    (difference[k] > 0 ? positive : negative) = true;
  }
  if (positive && negative) {
    e.verdict = ConvergenceVerdict::oscillatory;
    e.explanation = "successive differences change sign: the observable oscillates as h is refined, no order fits";
    return e;
  }

  // The asymptotic range is where the finest levels are: with the coarsest levels a ladder can
  // follow another power (the drum's angle does), and one power law fitted through all of them
  // then misses the limit. So the fit starts with every level and drops the coarsest while one
  // power law does not fit them: rejected at the 0.1 % level by its chi2 when the levels carry
  // uncertainties, outside the asymptotic range (as judged in fit_finest) when they do not. Down
  // to the finest three, which a power law fits exactly; if those give no fit, the widest fit
  // that did converge is kept, its uncertainties scaled by its chi2.
  const bool weighted = std::all_of(levels.begin(), levels.end(), [](const auto& l) { return l.uncertainty > 0; });
  ConvergenceEstimate best;
  std::optional<ConvergenceEstimate> widest_fit;
  for (std::size_t m = n; m >= 3; --m) {
    best = fit_finest(std::vector<LadderLevel>(levels.begin(), levels.begin() + static_cast<std::ptrdiff_t>(m)));
    if (best.fitted() && !widest_fit) widest_fit = best;
    const int dof = static_cast<int>(m) - 3;
    const bool power_law_fits =
        weighted ? dof == 0 || gsl_cdf_chisq_Q(best.chi2_per_dof * dof, dof) >= 1e-3 : best.asymptotic;
    if (best.fitted() && power_law_fits) break;
    if (m == 3 && !best.fitted() && widest_fit) best = *widest_fit;
  }
  best.levels = static_cast<int>(n);
  if (best.levels_used < best.levels && best.fitted())
    best.explanation += "; the " + std::to_string(best.levels - best.levels_used) +
                        " coarsest level(s) left out (one power law does not fit them with the finer ones)";
  return best;
}

}  // namespace drumdem

#include "studies/thesis_claims.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>

#include <gsl/gsl_fit.h>
#include <nlohmann/json.hpp>

#include "io/atomic_file.hpp"
#include "measure/dury.hpp"
#include "scene/scene.hpp"
#include "studies/gnuplot.hpp"

namespace drumdem {

std::string verdict_text(Verdict v) {
  switch (v) {
    case Verdict::holds:
      return "holds";
    case Verdict::does_not_hold:
      return "does not hold";
    case Verdict::not_resolved:
      return "not resolved";
    case Verdict::not_measured:
      return "not measured";
  }
  return "?";
}

Verdict expect_sign(double value, double uncertainty, int sign) {
  if (!std::isfinite(value)) return Verdict::not_measured;
  if (!std::isfinite(uncertainty)) return Verdict::not_resolved;  // nothing is resolved without an uncertainty
  const double signed_value = sign > 0 ? value : -value;
  if (signed_value > 2 * uncertainty) return Verdict::holds;
  if (signed_value < -2 * uncertainty) return Verdict::does_not_hold;
  return Verdict::not_resolved;
}

Verdict expect_within(double value, double uncertainty, double low, double high) {
  if (!std::isfinite(value)) return Verdict::not_measured;
  if (value >= low && value <= high) return Verdict::holds;
  if (!std::isfinite(uncertainty)) return Verdict::not_resolved;
  if (value + 2 * uncertainty < low || value - 2 * uncertainty > high) return Verdict::does_not_hold;
  return Verdict::not_resolved;
}

Verdict combine_verdicts(const std::vector<Verdict>& verdicts) {
  if (verdicts.empty()) return Verdict::not_measured;
  for (Verdict v : {Verdict::does_not_hold, Verdict::not_measured, Verdict::not_resolved})
    if (std::find(verdicts.begin(), verdicts.end(), v) != verdicts.end()) return v;
  return Verdict::holds;
}

std::optional<FittedSlope> fitted_slope(const std::vector<double>& x, const std::vector<double>& y,
                                        const std::vector<double>& u) {
  const std::size_t n = x.size();
  if (n < 3 || y.size() != n || u.size() != n) return std::nullopt;
  bool weighted = true;
  for (double e : u) weighted = weighted && std::isfinite(e) && e > 0;
  double c0 = 0, c1 = 0, cov00 = 0, cov01 = 0, cov11 = 0, chi2 = 0;
  if (weighted) {
    std::vector<double> w(n);
    for (std::size_t k = 0; k < n; ++k) w[k] = 1.0 / (u[k] * u[k]);
    gsl_fit_wlinear(x.data(), 1, w.data(), 1, y.data(), 1, n, &c0, &c1, &cov00, &cov01, &cov11, &chi2);
    // The points scatter more than their uncertainties say: trust the scatter.
    const double reduced = chi2 / static_cast<double>(n - 2);
    if (reduced > 1) cov11 *= reduced;
  } else {
    gsl_fit_linear(x.data(), 1, y.data(), 1, n, &c0, &c1, &cov00, &cov01, &cov11, &chi2);
  }
  double mean = 0, total = 0, residual = 0;
  for (double v : y) mean += v / static_cast<double>(n);
  for (std::size_t k = 0; k < n; ++k) {
    total += (y[k] - mean) * (y[k] - mean);
    residual += std::pow(y[k] - c0 - c1 * x[k], 2);
  }
  FittedSlope f;
  f.slope = c1;
  f.uncertainty = std::sqrt(cov11);
  f.intercept = c0;
  f.r_squared = total > 0 ? 1 - residual / total : 1.0;
  f.points = static_cast<int>(n);
  return f;
}

namespace {

using json = nlohmann::ordered_json;

// One configuration of the grid, with the values the claims are indexed by.
struct GridPoint {
  const Configuration* c;
  double rpm, froude, bond, mu;
};

struct Model {
  std::string name;
  std::string law;                // the friction law and its rolling resistance: what a stand-in must match
  std::vector<GridPoint> points;  // completed configurations only (with the stand-ins used in place of others)
  std::vector<GridPoint> all;     // every configuration, completed or not
};

struct Sample {
  double x, value, u;
  const GridPoint* point;
};

enum class Axis { froude, rpm, bond, mu };

double axis_of(const GridPoint& p, Axis a) {
  switch (a) {
    case Axis::froude:
      return p.froude;
    case Axis::rpm:
      return p.rpm;
    case Axis::bond:
      return p.bond;
    case Axis::mu:
      return p.mu;
  }
  return NAN;
}

bool same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); }

// The grid's fixed values: the base scene's speed and friction (the thesis's 30 rpm and 0.6).
struct Fixed {
  double rpm, mu;
};

// An observable's value at a point. A run whose profile has no inflection has no plug flow: depth
// 0. The configuration's mean then counts such seeds as 0, its uncertainty is their scatter (none
// for one seed: a single run's "no plug flow" is not an exact zero).
std::optional<std::pair<double, double>> observable(const GridPoint& p, const std::string& name) {
  const auto it = p.c->observables.find(name);
  if (it == p.c->observables.end() || !it->second.value) {
    if (name != "plug_flow_depth_over_R" || p.c->runs.empty()) return std::nullopt;
    const double n = static_cast<double>(p.c->runs.size());
    std::vector<double> depths;
    for (const auto* r : p.c->runs) depths.push_back(json_optional_number((*r)["observables"], name).value_or(0.0));
    double mean = 0, s2 = 0;
    for (double d : depths) mean += d / n;
    for (double d : depths) s2 += (d - mean) * (d - mean) / std::max(1.0, n - 1);
    return std::make_pair(mean, n > 1 ? std::sqrt(s2 / n) : NAN);
  }
  double value = *it->second.value;
  if (name == "surface_velocity") value = std::abs(value);  // the thesis's figures plot it negative
  return std::make_pair(value, it->second.uncertainty.value_or(NAN));
}

// The points along `axis`, the other two of (rpm, Bo, mu) held at the given values (NaN: any).
std::vector<Sample> series(const Model& m, const std::string& name, Axis axis, double rpm, double bond, double mu) {
  std::vector<Sample> out;
  for (const auto& p : m.points) {
    if (axis != Axis::rpm && axis != Axis::froude && std::isfinite(rpm) && !same(p.rpm, rpm)) continue;
    if (axis != Axis::bond && std::isfinite(bond) && !same(p.bond, bond)) continue;
    if (axis != Axis::mu && std::isfinite(mu) && !same(p.mu, mu)) continue;
    if (axis == Axis::mu && p.mu == 0) continue;  // mu = 0 is a case of its own (no flow)
    if (const auto v = observable(p, name)) out.push_back({axis_of(p, axis), v->first, v->second, &p});
  }
  std::sort(out.begin(), out.end(), [](const Sample& a, const Sample& b) { return a.x < b.x; });
  return out;
}

std::string number(double v, int digits = 3) { return format_significant(v, digits); }

// A test on the slope of an observable along an axis.
ClaimTest slope_test(const std::vector<Sample>& s, int sign, const std::string& what, const std::string& unit) {
  ClaimTest t;
  t.what = what;
  t.unit = unit;
  std::vector<double> x, y, u;
  for (const auto& p : s) {
    x.push_back(p.x);
    y.push_back(p.value);
    u.push_back(p.u);
  }
  if (const auto f = fitted_slope(x, y, u)) {
    t.value = f->slope;
    t.uncertainty = f->uncertainty;
    t.verdict = expect_sign(f->slope, f->uncertainty, sign);
  } else {
    t.value = t.uncertainty = NAN;
  }
  return t;
}

// A difference a - b of two samples, expected of a sign.
ClaimTest difference_test(const Sample* a, const Sample* b, int sign, const std::string& what,
                          const std::string& unit) {
  ClaimTest t;
  t.what = what;
  t.unit = unit;
  if (!a || !b) {
    t.value = t.uncertainty = NAN;
    return t;
  }
  t.value = a->value - b->value;
  t.uncertainty = std::hypot(a->u, b->u);  // NaN when either has none
  t.verdict = expect_sign(t.value, t.uncertainty, sign);
  return t;
}

// The spread (largest minus smallest) of a series, expected within [0, limit].
ClaimTest spread_test(const std::vector<Sample>& s, double limit, const std::string& what, const std::string& unit) {
  ClaimTest t;
  t.what = what;
  t.unit = unit;
  if (s.size() < 2) {
    t.value = t.uncertainty = NAN;
    return t;
  }
  const auto [lo, hi] = std::minmax_element(s.begin(), s.end(), [](auto& a, auto& b) { return a.value < b.value; });
  t.value = hi->value - lo->value;
  t.uncertainty = std::hypot(lo->u, hi->u);
  t.verdict = expect_within(t.value, t.uncertainty, 0.0, limit);
  return t;
}

ClaimTest level_test(const Sample* s, double low, double high, const std::string& what, const std::string& unit) {
  ClaimTest t;
  t.what = what;
  t.unit = unit;
  if (!s) {
    t.value = t.uncertainty = NAN;
    return t;
  }
  t.value = s->value;
  t.uncertainty = s->u;
  t.verdict = expect_within(t.value, t.uncertainty, low, high);
  return t;
}

// Chord slope between two samples, with its uncertainty.
std::pair<double, double> chord(const Sample& a, const Sample& b) {
  const double dx = b.x - a.x;
  return {(b.value - a.value) / dx, std::hypot(a.u, b.u) / std::abs(dx)};
}

// How a curve bends: the chord slope over its upper half minus that over its lower half
// (first, middle and last points), expected of a sign.
ClaimTest bend_test(const std::vector<Sample>& s, int sign, const std::string& what, const std::string& unit) {
  ClaimTest t;
  t.what = what;
  t.unit = unit;
  if (s.size() < 3) {
    t.value = t.uncertainty = NAN;
    return t;
  }
  const Sample& first = s.front();
  const Sample& middle = s[s.size() / 2];
  const Sample& last = s.back();
  const auto [low, u_low] = chord(first, middle);
  const auto [high, u_high] = chord(middle, last);
  t.value = high - low;
  // The middle point is in both chords: its error moves them in opposite directions.
  const double dx1 = middle.x - first.x, dx2 = last.x - middle.x;
  const double um = middle.u * (1 / dx1 + 1 / dx2);
  t.uncertainty = std::sqrt(std::pow(first.u / dx1, 2) + um * um + std::pow(last.u / dx2, 2));
  t.verdict = expect_sign(t.value, t.uncertainty, sign);
  return t;
}

const Sample* at_x(const std::vector<Sample>& s, double x) {
  for (const auto& p : s)
    if (same(p.x, x)) return &p;
  return nullptr;
}

// The values of one axis that have a series of at least three points for an observable, the
// other keys held at `fixed`: the Bo values with an rpm series, the rpm values with a Bo series.
//
// Only the longest such series count: the grid's own sweeps (Bo 0 ... 20 at 30 and 70 rpm), not
// the three Bo values that the rpm sweep leaves at every other rpm. Points are counted whether
// or not they completed, so a failed point does not drop its series.
std::vector<double> values_with_series(const Model& m, Axis along, Axis of, const Fixed& fixed) {
  std::set<double> candidates;
  for (const auto& p : m.all) candidates.insert(axis_of(p, of));
  std::map<double, std::size_t> length;
  for (double v : candidates)
    for (const auto& p : m.all) {
      if (!same(axis_of(p, of), v)) continue;
      if (of != Axis::rpm && along != Axis::rpm && along != Axis::froude && !same(p.rpm, fixed.rpm)) continue;
      if (of != Axis::mu && along != Axis::mu && !same(p.mu, fixed.mu)) continue;
      if (along == Axis::mu && p.mu == 0) continue;
      ++length[v];
    }
  std::size_t longest = 0;
  for (const auto& [v, n] : length) longest = std::max(longest, n);
  std::vector<double> out;
  for (const auto& [v, n] : length)
    if (n >= 3 && n == longest) out.push_back(v);
  return out;
}

// The global angles the cohesive Dury model is fitted to: every completed point at the grid's mu.
std::vector<DuryPoint> dury_points(const Model& m, const Fixed& fixed, double drum_radius) {
  std::vector<DuryPoint> points;
  for (const auto& p : m.points)
    if (same(p.mu, fixed.mu))
      if (const auto v = observable(p, "angle_global_deg"))
        points.push_back({p.rpm * 2 * std::numbers::pi / 60, drum_radius, p.bond, p.mu, v->first});
  return points;
}

struct ClaimText {
  const char *id, *section, *figures, *quote_fr, *quote_en, *criterion;
};

// The claims, in the thesis's order. Quotes are from ../shared/seed/thesis-rotating-drum.txt.
const std::vector<ClaimText>& claim_texts() {
  static const std::vector<ClaimText> texts = {
      {"three-regions", "4.1", "24(a)",
       "Quant à la région d'écoulement, elle est caractérisée par un profil de vitesse linéaire. [...] Ces trois "
       "régions sont présentes dans les profils de vitesse mesurés (voir Figure 24(a)).",
       "As for the flowing region, it has a linear velocity profile. [...] The three regions are present in the "
       "measured velocity profiles.",
       "Bo 0, 30 rpm: a straight line through the profile's bins from the second (below the "
       "one-diameter surface layer) to the flowing layer's depth has R^2 >= 0.95 (below 0.90: does not hold); "
       "below it the mean |velocity| in the drum frame is at most 10 % of the surface velocity (above 20 %: does "
       "not hold)."},
      {"flowing-layer-thickens", "4.1", "24(a)",
       "Lorsque la vitesse de rotation augmente, on remarque que cette épaisseur semble augmenter.",
       "As the rotation speed increases, this thickness seems to increase.",
       "Bo 0: the slope of the flowing-layer depth d/R against Fr is positive."},
      {"surface-velocity-falls-with-cohesion", "4.1", "24(b), 24(c), 26",
       "plus la poudre est cohésive, plus la vitesse des grains à la surface [...] est faible. [...] la vitesse "
       "des grains de surface passe de ~-0.8m/s dans le cas sans cohésion à ~-0.5m/s pour le cas le plus "
       "cohésif.",
       "The more cohesive the powder, the lower the surface grains' velocity [...] from about 0.8 m/s without "
       "cohesion to about 0.5 m/s in the most cohesive case.",
       "At each rpm with a Bo series: the slope of |surface velocity| against Bo is negative."},
      {"surface-velocity-linear-in-rpm", "4.2", "24(b), 24(c), 29",
       "Cela implique donc que si la vitesse de rotation augmente, la vitesse d'écoulement en surface augmente "
       "linéairement.",
       "This implies that if the rotation speed increases, the surface flow velocity increases linearly.",
       "At each Bo with an rpm series: the slope of |surface velocity| against rpm is positive, and a straight line "
       "explains it: R^2 >= 0.95 (below 0.90: does not hold)."},
      {"no-plug-flow-without-cohesion", "4.2", "30",
       "À vitesse de rotation moyenne, on retrouve l'inexistence de plug flow sans cohésion.",
       "At moderate rotation speed, there is no plug flow without cohesion.",
       "30 rpm, Bo 0: plug-flow depth d/R within [0, 0.05] (none measured counts as 0)."},
      {"plug-flow-grows-and-saturates", "4.2", "30",
       "En augmentant la cohésion, la taille de la région de plug flow augmente rapidement puis sature à environ "
       "un tiers de l'empilement.",
       "As cohesion increases, the plug-flow region grows quickly, then saturates at about a third of the pile.",
       "30 rpm: plug depth at the largest Bo minus at Bo 0 is positive; at the largest Bo it is within [0.25, 0.42] "
       "(the pile is about one radius deep at its middle, so a third is about 0.33 R); its chord slope over the "
       "upper half of the Bo range is below that over the lower half (it saturates)."},
      {"plug-flow-independent-of-froude", "4.2", "29",
       "On constate que le nombre de Froude n'a pas beaucoup d'effet sur le plug flow car la taille de cette "
       "région epsilon = d/R est quasi constante.",
       "The Froude number has little effect on plug flow: the size of that region d/R is almost constant.",
       "At each Bo > 0 with an rpm series: the plug depth's spread over the series is at most 0.1 R."},
      {"theta-bottom-falls-with-froude", "4.3", "34, 35, 36",
       "lorsque le nombre de Froude augmente, l'angle d'écoulement inférieur theta_bottom diminue.",
       "As the Froude number increases, the lower angle theta_bottom decreases.",
       "At each Bo with an rpm series: the slope of theta_bottom against Fr is negative."},
      {"theta-mid-rises-with-froude", "4.3", "34, 35, 36",
       "L'angle du milieu theta_mid augmente peu importe l'intensité de la cohésion",
       "The middle angle theta_mid increases whatever the cohesion.",
       "At each Bo with an rpm series: the slope of theta_mid against Fr is positive."},
      {"theta-top-eventually-falls", "4.3", "34, 35, 36",
       "l'angle supérieur theta_top dépend de la cohésion entre les grains mais finit toujours par diminuer, voire "
       "même devenir négatif.",
       "The upper angle theta_top depends on cohesion but always ends up decreasing, even becoming negative.",
       "At each Bo with an rpm series (three points or more): theta_top at the largest Fr minus theta_top at the "
       "next smaller Fr is negative (it is falling at the fast end)."},
      {"cohesion-raises-theta-bottom", "4.3", "37, 38",
       "On observe que lorsque la cohésion augmente, l'angle inférieur augmente",
       "As cohesion increases, the lower angle increases.",
       "At each rpm with a Bo series: the slope of theta_bottom against Bo is positive."},
      {"cohesion-lowers-theta-top", "4.3", "37, 38", "[...] et l'angle supérieur diminue.",
       "[...] and the upper angle decreases.",
       "At each rpm with a Bo series: the slope of theta_top against Bo is negative."},
      {"theta-mid-constant-with-cohesion", "4.3", "37, 38", "L'angle d'écoulement central reste constant.",
       "The central angle stays constant.",
       "At each rpm with a Bo series: theta_mid's spread over the series is at most 2 degrees."},
      {"global-angle-follows-dury", "4.3", "39, 41",
       "Le modèle théorique prédit donc une croissance de l'angle d'écoulement avec la vitesse de rotation en "
       "accord avec les résultats numériques [...] on remarque que tan theta ~ omega^(1/3).",
       "The model predicts a growth of the flow angle with rotation speed in agreement with the numerical results "
       "[...] tan theta ~ omega^(1/3).",
       "At each Bo with an rpm series: the slope of the global angle against Fr is positive; the cohesive Dury model "
       "(one parameter c, MODEL.md section 7) fitted to every mu = 0.6 point has an RMS residual of at most 1.5 "
       "degrees (above 3: does not hold)."},
      {"global-angle-slight-maximum-in-bond", "4.3", "42",
       "Alors que le modèle prédit une évolution presque constante, les résultats montrent un léger maximum.",
       "While the model predicts an almost constant angle, the results show a slight maximum.",
       "At each rpm with a Bo series: the largest global angle at an interior Bo minus the larger of the two ends "
       "is positive."},
      {"friction-flattens-the-surface", "4.3", "43, 44",
       "le coefficient a une légère tendance à aplanir la surface (voir Figure 43) voire à la rendre convexe (voir "
       "Figure 44).",
       "Friction slightly tends to flatten the surface, or even to make it convex.",
       "At each Bo with a mu series (30 rpm): the slope of theta_bottom - theta_top (positive on a convex surface) "
       "against mu is positive."},
      {"friction-leaves-global-angle", "4.3", "45", "cet angle ne semble pas influencé par le coefficient de friction.",
       "This angle does not seem influenced by the friction coefficient.",
       "At each Bo with a mu series (30 rpm, mu 0.2 to 1): the global angle's spread is at most 1 degree (the "
       "study's tolerance)."},
      {"friction-hardly-moves-the-flow", "4.1", "27",
       "Il semble que, peu importe que la poudre soit cohésive ou pas, le coefficient de friction n'a pas un effet "
       "remarquable sur l'écoulement granulaire.",
       "Whether the powder is cohesive or not, the friction coefficient seems to have no remarkable effect on the "
       "flow.",
       "At each Bo with a mu series (30 rpm, mu 0.2 to 1): the surface velocity's spread is at most 0.05 m/s and the "
       "flowing layer's at most 0.05 R."},
      {"no-flow-without-friction", "4.3", "43",
       "Par conséquent, l'empilement reste statique dans le fond du tambour et aucun écoulement granulaire ne se "
       "produit.",
       "The pile therefore stays at rest at the bottom of the drum and no granular flow occurs.",
       "mu = 0, Bo 0, 30 rpm: the global angle is within [-3, 3] degrees (the pile is not lifted)."},
      {"isoperimetric-falls-with-froude", "4.4", "47",
       "lorsque la vitesse de rotation augmente, le rapport isopérimétrique diminue. [...] cette décroissance est "
       "non-linéaire : le rapport isopérimétrique diminue fortement [...] puis se stabilise",
       "As the rotation speed increases, the isoperimetric ratio decreases [...] non-linearly: steeply first, then "
       "levelling off.",
       "At each Bo with an rpm series: the slope of the ratio against Fr is negative, and its chord slope over the "
       "upper half of the Fr range minus that over the lower half is positive (steeper at low Fr)."},
      {"isoperimetric-rises-with-bond", "4.4", "48", "plus la cohésion est importante, plus le rapport est grand",
       "The stronger the cohesion, the larger the ratio.",
       "At each rpm with a Bo series: the slope of the ratio against Bo is positive."},
      {"sigma-theta-mid-grows-without-cohesion", "4.5", "52",
       "elle continue à osciller de plus en plus fort dans le cas non cohésif.",
       "[the surface] keeps oscillating more and more strongly in the non-cohesive case.",
       "Bo 0: the slope of sigma_theta_mid against Fr is positive."},
      {"sigma-theta-mid-levels-with-cohesion", "4.5", "52",
       "Alors que la surface semble se stabiliser dans les cas cohésifs à nombre de Froude élevé",
       "While the surface seems to settle in the cohesive cases at high Froude number",
       "At each Bo > 0 with an rpm series: sigma_theta_mid's chord slope over the upper half of the Fr range is "
       "below Bo 0's (Bo 0's minus this one's is positive)."},
      {"fluctuations-grow-with-froude", "4.5", "51",
       "peu importe l'intensité de la cohésion, les variations sont plus importantes lorsque le nombre de Froude "
       "augmente.",
       "Whatever the cohesion, the variations are larger as the Froude number increases.",
       "At each Bo with an rpm series: the slope of <sigma>/d against Fr is positive."},
      {"cohesive-cracks-at-high-froude", "4.5", "51, 54, 55",
       "On constate qu'à vitesse de rotation élevée, la couche de surface d'une poudre cohésive se déchire "
       "fréquemment en des portions plus petites appelées cracks [...] Les fluctuations spatio-temporelles sont "
       "donc élevées",
       "At high rotation speed the surface layer of a cohesive powder often tears into smaller pieces called "
       "cracks [...] so the spatio-temporal fluctuations are large.",
       "At the largest rpm with an rpm series at Bo 0 and at the largest Bo: <sigma>/d with cohesion minus without "
       "is positive."},
  };
  return texts;
}

// The tests of one claim for one model.
ClaimOutcome evaluate(const std::string& id, const Model& m, const Fixed& fixed, const Scene& base) {
  ClaimOutcome o;
  auto& tests = o.tests;
  const auto bonds_with_rpm_series = values_with_series(m, Axis::froude, Axis::bond, fixed);
  const auto rpms_with_bond_series = values_with_series(m, Axis::bond, Axis::rpm, fixed);
  const auto bonds_with_mu_series = values_with_series(m, Axis::mu, Axis::bond, fixed);
  const auto along_froude = [&](const std::string& name, double bond) {
    return series(m, name, Axis::froude, NAN, bond, fixed.mu);
  };
  const auto along_bond = [&](const std::string& name, double rpm) {
    return series(m, name, Axis::bond, rpm, NAN, fixed.mu);
  };
  const auto along_mu = [&](const std::string& name, double bond) {
    return series(m, name, Axis::mu, fixed.rpm, bond, NAN);
  };
  const auto per_bond_slope = [&](const std::string& name, int sign, const std::string& symbol,
                                  const std::string& unit) {
    for (double b : bonds_with_rpm_series)
      tests.push_back(slope_test(along_froude(name, b), sign, "slope of " + symbol + " against Fr at Bo " + number(b),
                                 unit + " per unit Fr"));
  };
  const auto per_rpm_slope = [&](const std::string& name, int sign, const std::string& symbol,
                                 const std::string& unit) {
    for (double r : rpms_with_bond_series)
      tests.push_back(slope_test(along_bond(name, r), sign,
                                 "slope of " + symbol + " against Bo at " + number(r) + " rpm", unit + " per unit Bo"));
  };

  if (id == "three-regions") {
    const auto s = series(m, "flowing_layer_depth_over_R", Axis::rpm, NAN, 0.0, fixed.mu);
    const Sample* at = at_x(s, fixed.rpm);
    const auto v = series(m, "surface_velocity", Axis::rpm, NAN, 0.0, fixed.mu);
    const Sample* surface = at_x(v, fixed.rpm);
    ClaimTest linear{"R^2 of a line through the flowing layer's profile", NAN, NAN, "", Verdict::not_measured};
    ClaimTest still{"mean |v| below the flowing layer / surface velocity", NAN, NAN, "", Verdict::not_measured};
    if (at && surface) {
      const Configuration& c = *at->point->c;
      std::vector<double> x, y, u_empty;
      double below = 0;
      int below_bins = 0;
      for (std::size_t k = 1; k < c.profile_depth.size(); ++k) {
        const double d = c.profile_depth[k], vel = c.profile_velocity[k];
        if (!std::isfinite(d) || !std::isfinite(vel)) continue;
        if (d <= at->value) {
          x.push_back(d);
          y.push_back(vel);
        } else if (d <= 0.9 * c.profile_depth.back()) {
          below += std::abs(vel);
          ++below_bins;
        }
      }
      u_empty.assign(x.size(), 0.0);
      if (const auto f = fitted_slope(x, y, u_empty)) {
        linear.value = f->r_squared;
        linear.uncertainty = 0;
        linear.verdict = f->r_squared >= 0.95  ? Verdict::holds
                         : f->r_squared < 0.90 ? Verdict::does_not_hold
                                               : Verdict::not_resolved;
      }
      if (below_bins > 0 && surface->value > 0) {
        still.value = below / below_bins / surface->value;
        still.uncertainty = 0;
        still.verdict = still.value <= 0.1  ? Verdict::holds
                        : still.value > 0.2 ? Verdict::does_not_hold
                                            : Verdict::not_resolved;
      }
    }
    tests.push_back(linear);
    tests.push_back(still);
  } else if (id == "flowing-layer-thickens") {
    tests.push_back(slope_test(along_froude("flowing_layer_depth_over_R", 0.0), +1,
                               "slope of the flowing-layer depth against Fr at Bo 0", "R per unit Fr"));
  } else if (id == "surface-velocity-falls-with-cohesion") {
    per_rpm_slope("surface_velocity", -1, "|surface velocity|", "m/s");
  } else if (id == "surface-velocity-linear-in-rpm") {
    for (double b : bonds_with_rpm_series) {
      const auto s = series(m, "surface_velocity", Axis::rpm, NAN, b, fixed.mu);
      tests.push_back(slope_test(s, +1, "slope of |surface velocity| against rpm at Bo " + number(b), "m/s per rpm"));
      std::vector<double> x, y, u;
      for (const auto& p : s) x.push_back(p.x), y.push_back(p.value), u.push_back(p.u);
      ClaimTest t{"R^2 of the line at Bo " + number(b), NAN, NAN, "", Verdict::not_measured};
      if (const auto f = fitted_slope(x, y, u)) {
        t.value = f->r_squared;
        t.uncertainty = 0;
        t.verdict = f->r_squared >= 0.95  ? Verdict::holds
                    : f->r_squared < 0.90 ? Verdict::does_not_hold
                                          : Verdict::not_resolved;
      }
      tests.push_back(t);
    }
  } else if (id == "no-plug-flow-without-cohesion") {
    const auto s = series(m, "plug_flow_depth_over_R", Axis::rpm, NAN, 0.0, fixed.mu);
    tests.push_back(
        level_test(at_x(s, fixed.rpm), 0.0, 0.05, "plug-flow depth at Bo 0, " + number(fixed.rpm) + " rpm", "R"));
  } else if (id == "plug-flow-grows-and-saturates") {
    const auto s = along_bond("plug_flow_depth_over_R", fixed.rpm);
    const Sample* first = s.empty() ? nullptr : &s.front();
    const Sample* last = s.empty() ? nullptr : &s.back();
    tests.push_back(difference_test(
        last, first, +1, "plug depth at the largest Bo minus at the smallest, " + number(fixed.rpm) + " rpm", "R"));
    tests.push_back(level_test(last, 0.25, 0.42, "plug depth at the largest Bo", "R"));
    tests.push_back(
        bend_test(s, -1, "upper-half chord slope minus lower-half, plug depth against Bo", "R per unit Bo"));
  } else if (id == "plug-flow-independent-of-froude") {
    for (double b : bonds_with_rpm_series)
      if (b > 0)
        tests.push_back(spread_test(along_froude("plug_flow_depth_over_R", b), 0.1,
                                    "spread of the plug depth over the rpm series at Bo " + number(b), "R"));
  } else if (id == "theta-bottom-falls-with-froude") {
    per_bond_slope("angle_bottom_deg", -1, "theta_bottom", "deg");
  } else if (id == "theta-mid-rises-with-froude") {
    per_bond_slope("angle_mid_deg", +1, "theta_mid", "deg");
  } else if (id == "theta-top-eventually-falls") {
    for (double b : bonds_with_rpm_series) {
      const auto s = along_froude("angle_top_deg", b);
      const std::size_t n = s.size();
      tests.push_back(difference_test(n >= 3 ? &s[n - 1] : nullptr, n >= 3 ? &s[n - 2] : nullptr, -1,
                                      "theta_top at the largest Fr minus at the one below, Bo " + number(b), "deg"));
    }
  } else if (id == "cohesion-raises-theta-bottom") {
    per_rpm_slope("angle_bottom_deg", +1, "theta_bottom", "deg");
  } else if (id == "cohesion-lowers-theta-top") {
    per_rpm_slope("angle_top_deg", -1, "theta_top", "deg");
  } else if (id == "theta-mid-constant-with-cohesion") {
    for (double r : rpms_with_bond_series)
      tests.push_back(spread_test(along_bond("angle_mid_deg", r), 2.0,
                                  "spread of theta_mid over Bo at " + number(r) + " rpm", "deg"));
  } else if (id == "global-angle-follows-dury") {
    per_bond_slope("angle_global_deg", +1, "the global angle", "deg");
    const auto points = dury_points(m, fixed, base.drum->radius);
    ClaimTest t{"RMS residual of the Dury fit", NAN, NAN, "deg", Verdict::not_measured};
    if (points.size() >= 3) {
      try {
        const DuryFit fit = fit_dury(points);
        t.what += " (c = " + number(fit.c) + " +- " + number(fit.c_uncertainty) + " s/m^2, " +
                  std::to_string(fit.points) + " points)";
        t.value = fit.residual_rms_deg;
        t.uncertainty = 0;
        t.verdict = fit.residual_rms_deg <= 1.5 ? Verdict::holds
                    : fit.residual_rms_deg > 3  ? Verdict::does_not_hold
                                                : Verdict::not_resolved;
      } catch (const std::exception& e) {
        t.what += " (no fit: " + std::string(e.what()) + ")";
      }
    }
    tests.push_back(t);
  } else if (id == "global-angle-slight-maximum-in-bond") {
    for (double r : rpms_with_bond_series) {
      const auto s = along_bond("angle_global_deg", r);
      const Sample* interior = nullptr;
      for (std::size_t k = 1; k + 1 < s.size(); ++k)
        if (!interior || s[k].value > interior->value) interior = &s[k];
      const Sample* end = s.empty() ? nullptr : (s.front().value > s.back().value ? &s.front() : &s.back());
      tests.push_back(difference_test(
          interior, end, +1, "largest interior global angle minus the larger end, " + number(r) + " rpm", "deg"));
    }
  } else if (id == "friction-flattens-the-surface") {
    for (double b : bonds_with_mu_series) {
      const auto bottom = along_mu("angle_bottom_deg", b), top = along_mu("angle_top_deg", b);
      std::vector<Sample> convexity;
      for (const auto& p : bottom)
        if (const Sample* q = at_x(top, p.x))
          convexity.push_back({p.x, p.value - q->value, std::hypot(p.u, q->u), p.point});
      tests.push_back(slope_test(convexity, +1, "slope of theta_bottom - theta_top against mu at Bo " + number(b),
                                 "deg per unit mu"));
    }
  } else if (id == "friction-leaves-global-angle") {
    for (double b : bonds_with_mu_series)
      tests.push_back(spread_test(along_mu("angle_global_deg", b), 1.0,
                                  "spread of the global angle over mu at Bo " + number(b), "deg"));
  } else if (id == "friction-hardly-moves-the-flow") {
    for (double b : bonds_with_mu_series) {
      tests.push_back(spread_test(along_mu("surface_velocity", b), 0.05,
                                  "spread of |surface velocity| over mu at Bo " + number(b), "m/s"));
      tests.push_back(spread_test(along_mu("flowing_layer_depth_over_R", b), 0.05,
                                  "spread of the flowing-layer depth over mu at Bo " + number(b), "R"));
    }
  } else if (id == "no-flow-without-friction") {
    const GridPoint* p0 = nullptr;
    for (const auto& p : m.points)
      if (p.mu == 0 && p.bond == 0 && same(p.rpm, fixed.rpm)) p0 = &p;
    std::optional<Sample> s;
    if (p0)
      if (const auto v = observable(*p0, "angle_global_deg")) s = Sample{0.0, v->first, v->second, p0};
    tests.push_back(level_test(s ? &*s : nullptr, -3.0, 3.0, "global angle at mu = 0, Bo 0", "deg"));
  } else if (id == "isoperimetric-falls-with-froude") {
    for (double b : bonds_with_rpm_series) {
      const auto s = along_froude("isoperimetric_ratio", b);
      tests.push_back(slope_test(s, -1, "slope of the ratio against Fr at Bo " + number(b), "per unit Fr"));
      tests.push_back(bend_test(s, +1, "upper-half chord slope minus lower-half, ratio against Fr at Bo " + number(b),
                                "per unit Fr"));
    }
  } else if (id == "isoperimetric-rises-with-bond") {
    per_rpm_slope("isoperimetric_ratio", +1, "the ratio", "1");
  } else if (id == "sigma-theta-mid-grows-without-cohesion") {
    tests.push_back(slope_test(along_froude("fluct_theta_mid_deg", 0.0), +1,
                               "slope of sigma_theta_mid against Fr at Bo 0", "deg per unit Fr"));
  } else if (id == "sigma-theta-mid-levels-with-cohesion") {
    const auto upper_chord = [&](double b) -> std::optional<Sample> {
      const auto s = along_froude("fluct_theta_mid_deg", b);
      if (s.size() < 3) return std::nullopt;
      const auto [slope, u] = chord(s[s.size() / 2], s.back());
      return Sample{0.0, slope, u, nullptr};
    };
    const auto reference = upper_chord(0.0);
    for (double b : bonds_with_rpm_series)
      if (b > 0) {
        const auto mine = upper_chord(b);
        tests.push_back(difference_test(reference ? &*reference : nullptr, mine ? &*mine : nullptr, +1,
                                        "Bo 0's upper-half chord slope of sigma_theta_mid minus Bo " + number(b) + "'s",
                                        "deg per unit Fr"));
      }
  } else if (id == "fluctuations-grow-with-froude") {
    per_bond_slope("fluct_spatiotemporal_over_d", +1, "<sigma>/d", "1");
  } else if (id == "cohesive-cracks-at-high-froude") {
    const auto without = along_froude("fluct_spatiotemporal_over_d", 0.0);
    double largest_bond = 0;
    for (double b : bonds_with_rpm_series) largest_bond = std::max(largest_bond, b);
    const auto with = along_froude("fluct_spatiotemporal_over_d", largest_bond);
    const Sample* a = with.empty() ? nullptr : &with.back();
    const Sample* b = (a && largest_bond > 0) ? at_x(without, a->x) : nullptr;
    tests.push_back(
        difference_test(a, b, +1, "<sigma>/d at Bo " + number(largest_bond) + " minus at Bo 0, largest rpm", "1"));
  }
  std::vector<Verdict> verdicts;
  for (const auto& t : tests) verdicts.push_back(t.verdict);
  o.verdict = combine_verdicts(verdicts);
  return o;
}

// The models the study ran: one per combination of the swept keys other than the grid's own
// (drum.rpm, cohesion.bond, contact.friction): the friction law, dt, and any other key a study
// sweeps, so that points of two schemes, say, are never pooled in one fit. Rolling resistance
// belongs to its law: its mu = 0 points run without it (it needs friction).
std::vector<Model> models_of(const StudyAnalysis& analysis, const Scene& base) {
  std::vector<Model> out;
  std::map<std::string, std::size_t> index;
  std::map<std::string, double> rolling;
  for (const auto& c : analysis.configurations) {
    std::string law = friction_model_key(base.contact.friction_model);
    std::string rolling_label, others;
    for (const auto& [key, label] : c.settings) {
      if (key == "contact.friction_model")
        law = label;
      else if (key == "rolling.friction")
        rolling_label = label;
      else if (key != "drum.rpm" && key != "cohesion.bond" && key != "contact.friction" && key != "integrator.dt")
        others += ", " + setting_name(key, c.settings) + " " + label;
    }
    const std::string key = law + others + ", dt " + short_number(c.dt);
    if (!index.count(key)) {
      index[key] = out.size();
      out.push_back({key, law, {}, {}});
    }
    if (!rolling_label.empty()) rolling[key] = std::max(rolling[key], std::stod(rolling_label));
    const auto value = [&](const std::string& k, double fallback) {
      const double v = axis_value(c, k);
      return std::isfinite(v) ? v : fallback;
    };
    GridPoint p{&c, value("drum.rpm", base.drum->rpm), 0.0, value("cohesion.bond", base.cohesion.bond),
                value("contact.friction", base.contact.friction)};
    const double omega = p.rpm * 2 * std::numbers::pi / 60;
    p.froude = omega * omega * base.drum->radius / base.gravity;
    out[index[key]].all.push_back(p);
    if (c.completed()) out[index[key]].points.push_back(p);
  }
  for (auto& m : out) {
    const double r = rolling.count(m.name) ? rolling[m.name] : base.rolling.friction;
    if (r > 0) {
      const auto comma = m.name.find(',');
      m.name = m.name.substr(0, comma) + " + rolling " + number(r) + m.name.substr(comma);
      m.law += " + rolling " + number(r);
    }
  }
  return out;
}

Scene base_scene(const Study& study);

// The stand-in study's [set] values that the grid's [set] does not give alike: what its numerics
// change (contact.stiffness = 800.0, say).
std::string changed_settings(const Study& grid, const Study& stand_ins) {
  std::string out;
  for (const auto& setting : stand_ins.set) {  // not a structured binding: clang 14 cannot capture one
    const bool alike = std::any_of(grid.set.begin(), grid.set.end(), [&](const auto& g) { return g == setting; });
    if (!alike) out += (out.empty() ? "" : ", ") + setting.first + " = " + setting.second;
  }
  return out;
}

// A seed of the configuration stopped at a numerical fault: a run that failed, not one killed or
// refused a write (point.json's retry: running the study again reruns those), nor one still pending.
bool stopped_at_a_fault(const Configuration& c) {
  return std::any_of(c.runs.begin(), c.runs.end(), [](const nlohmann::json* run) {
    return run->value("status", "") == to_string(PointStatus::failed) && !run->value("retry", false);
  });
}

// Puts each completed stand-in configuration in place of the grid's configuration of the same law,
// rpm, Bo and mu when a seed of that one stopped at a fault (stopped_at_a_fault), and records every stand-in: used, or
// compared with the grid's configuration where both completed (the offset its numerics make).
std::vector<StandInRecord> apply_stand_ins(std::vector<Model>& models, const Study& grid, const StandIns& stand_ins) {
  std::vector<StandInRecord> records;
  if (!stand_ins.study || !stand_ins.analysis) return records;
  const Scene stand_in_base = base_scene(*stand_ins.study);
  std::vector<Model> companions = models_of(*stand_ins.analysis, stand_in_base);
  const std::string changed = changed_settings(grid, *stand_ins.study);
  for (const auto& companion : companions) {
    Model* target = nullptr;
    for (auto& m : models) {
      if (m.law != companion.law) continue;
      if (target)
        throw StudyError(stand_ins.study->file.string() + ": its " + companion.law +
                         " configurations could stand in for " + target->name + " or " + m.name + " of " +
                         grid.file.string() + "; allowed: a stand-in's friction law is one model of the grid");
      target = &m;
    }
    if (!target)
      throw StudyError(stand_ins.study->file.string() + ": it runs " + companion.law + ", which " + grid.file.string() +
                       " does not; allowed: the grid's friction laws (with their rolling resistance)");
    for (const auto& q : companion.all) {
      StandInRecord r;
      r.model = target->name;
      r.where = "rpm " + number(q.rpm) + ", Bo " + number(q.bond) + ", mu " + number(q.mu);
      r.numerics = companion.name.substr(companion.law.size() + 2);  // its other swept keys and dt
      if (!changed.empty()) r.numerics = changed + ", " + r.numerics;
      const auto found = std::find_if(target->all.begin(), target->all.end(), [&](const GridPoint& p) {
        return same(p.rpm, q.rpm) && same(p.bond, q.bond) && same(p.mu, q.mu);
      });
      const auto status_of = [](const Configuration& c) {
        return std::string(to_string(c.status)) + (c.diagnostic.empty() ? "" : ": " + c.diagnostic);
      };
      r.stand_in = status_of(*q.c);
      if (found == target->all.end()) {
        r.grid = "not in the grid";
      } else {
        r.grid = status_of(*found->c);
        if (stopped_at_a_fault(*found->c) && q.c->completed()) {
          r.used = true;
          target->points.push_back(q);
        } else if (found->c->completed() && q.c->completed()) {
          for (const char* name :
               {"angle_global_deg", "angle_mid_deg", "angle_bottom_deg", "angle_top_deg", "surface_velocity",
                "flowing_layer_depth_over_R", "plug_flow_depth_over_R", "isoperimetric_ratio", "fluct_theta_mid_deg"}) {
            const auto a = observable(q, name), b = observable(*found, name);
            if (!a || !b) continue;
            r.offsets.push_back(
                {name, a->first - b->first, std::hypot(a->second, b->second), "", Verdict::not_measured});
          }
        }
      }
      records.push_back(std::move(r));
    }
  }
  return records;
}

Scene base_scene(const Study& study) {
  Scene scene = load_scene(study.scene, parse_overrides(study.base_overrides()));
  if (!scene.drum)
    throw StudyError(study.file.string() + ": claims = \"thesis-section4\" needs a drum scene; " +
                     study.scene.string() + " has no [drum]");
  return scene;
}

// The grid's fixed speed and friction (the thesis's 30 rpm and 0.6): the study's [reference]
// values when it names them, otherwise the base scene's.
Fixed fixed_values(const Study& study, const Scene& base) {
  Fixed f{base.drum->rpm, base.contact.friction};
  if (study.reference.count("drum.rpm")) f.rpm = std::stod(study.reference.at("drum.rpm"));
  if (study.reference.count("contact.friction")) f.mu = std::stod(study.reference.at("contact.friction"));
  return f;
}

// Markdown table cells cannot hold a bare '|'.
std::string escaped(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

std::string cell(const ClaimOutcome& o) {
  std::string s = "**" + verdict_text(o.verdict) + "**";
  for (const auto& t : o.tests) {
    s += "<br>" + escaped(t.what) + ": ";
    if (!std::isfinite(t.value))
      s += "n/a";
    else
      s += number(t.value) +
           (!std::isfinite(t.uncertainty) ? " ± ? (no uncertainty)"
            : t.uncertainty > 0           ? " ± " + number(t.uncertainty, 2)
                                          : "") +
           (t.unit.empty() || t.unit == "1" ? "" : " " + t.unit);
    s += " (" + verdict_text(t.verdict) + ")";
  }
  return s;
}

// One figure: an observable along an axis, one curve per (model, fixed value), a model's curves
// sharing a dash type.
// Text inside a gnuplot single-quoted string: a quote is doubled.
std::string gp(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out;
}

struct Curve {
  std::string title;
  std::vector<Sample> samples;
  int dash;            // one per model
  int colour = 1;      // one per observable and fixed value, the same in every model
  bool model = false;  // a model's curve (a thin line, no points), not measurements
};

void figure(const std::filesystem::path& dir, const std::string& stem, const std::string& title,
            const std::string& x_label, const std::string& y_label, const std::vector<Curve>& curves) {
  std::ofstream data(dir / (stem + ".dat"));
  data << "# " << title << "\n# x value uncertainty; one block per curve\n";
  bool any = false;
  for (const auto& c : curves) {
    data << "# " << c.title << "\n";
    for (const auto& s : c.samples) data << s.x << " " << s.value << " " << (std::isfinite(s.u) ? s.u : 0.0) << "\n";
    data << "\n\n";
    any = any || !c.samples.empty();
  }
  data.close();
  std::ostringstream g;
  g << "set terminal pngcairo size 760,520 enhanced font 'Sans,10'\nset output '" << stem << ".png'\nset grid\n"
    << "set key outside bottom center horizontal maxrows 4 font ',9'\nset title '" << gp(title) << "'\nset xlabel '"
    << gp(x_label) << "'\nset ylabel '" << gp(y_label) << "'\n";
  if (!any) {
    g << "set label 1 'no point of the study has a value here' at graph 0.5, 0.5 center\nset yrange [0:1]\nplot 0 "
         "notitle lc rgb 'white'\n";
  } else {
    g << "plot ";
    for (std::size_t k = 0; k < curves.size(); ++k)
      g << (k ? ", " : "") << "'" << stem << ".dat' index " << k
        << (curves[k].model ? " using 1:2 with lines lw 0.8 dt 3"
                            : " using 1:2:3 with yerrorlines dt " + std::to_string(curves[k].dash))
        << " lc " << ((curves[k].colour - 1) % 8 + 1)
        << (curves[k].model ? "" : " pt " + std::to_string(curves[k].dash * 2 % 12 + 4)) << " title '"
        << gp(curves[k].title) << "'";
    g << "\n";
  }
  run_gnuplot(dir / (stem + ".gp"), g.str());
}

void profile_figure(const std::filesystem::path& dir, const std::string& stem, const std::string& title,
                    const std::vector<std::pair<std::string, const Configuration*>> profiles) {
  std::ofstream data(dir / (stem + ".dat"));
  data << "# " << title << "\n# depth d/R, drum-frame velocity (m/s), uncertainty; one block per profile\n";
  for (const auto& [name, c] : profiles) {
    data << "# " << name << "\n";
    for (std::size_t k = 0; k < c->profile_depth.size(); ++k)
      if (std::isfinite(c->profile_depth[k]) && std::isfinite(c->profile_velocity[k]))
        data << c->profile_depth[k] << " " << c->profile_velocity[k] << " " << c->profile_uncertainty[k] << "\n";
    data << "\n\n";
  }
  data.close();
  std::ostringstream g;
  g << "set terminal pngcairo size 760,520 enhanced font 'Sans,10'\nset output '" << stem << ".png'\nset grid\n"
    << "set key outside bottom center horizontal maxrows 4 font ',9'\nset title '" << gp(title)
    << "'\nset xlabel 'depth d/R'\nset ylabel 'velocity in the drum frame (m/s)'\n";
  if (profiles.empty()) {
    g << "set label 1 'no profile' at graph 0.5, 0.5 center\nset yrange [0:1]\nplot 0 notitle lc rgb 'white'\n";
  } else {
    g << "plot ";
    for (std::size_t k = 0; k < profiles.size(); ++k)
      g << (k ? ", " : "") << "'" << stem << ".dat' index " << k << " using 1:2 with lines lw 1.5 lc " << (k % 8 + 1)
        << " dt " << (profiles[k].first.find("cundall") != std::string::npos ? 2 : 1) << " title '"
        << gp(profiles[k].first) << "'";
    g << "\n";
  }
  run_gnuplot(dir / (stem + ".gp"), g.str());
}

// The counterparts of the thesis's data figures: both models on the same axes (a model per dash
// type). Returns (thesis figure, png) pairs for the report.
std::vector<std::pair<std::string, std::string>> write_figures(const std::vector<Model>& models, const Fixed& fixed,
                                                               double drum_radius, double gravity,
                                                               const std::filesystem::path& dir) {
  std::vector<std::pair<std::string, std::string>> out;
  std::set<double> bonds_rpm, rpms_bond, bonds_mu;
  for (const auto& m : models) {
    for (double b : values_with_series(m, Axis::froude, Axis::bond, fixed)) bonds_rpm.insert(b);
    for (double r : values_with_series(m, Axis::bond, Axis::rpm, fixed)) rpms_bond.insert(r);
    for (double b : values_with_series(m, Axis::mu, Axis::bond, fixed)) bonds_mu.insert(b);
  }
  const std::vector<std::pair<std::string, std::string>> angles = {
      {"angle_bottom_deg", "theta_{bottom}"}, {"angle_mid_deg", "theta_{mid}"}, {"angle_top_deg", "theta_{top}"}};
  using Fixings = std::vector<std::pair<std::string, std::vector<double>>>;  // label, {rpm, Bo, mu}
  const auto curves_of = [&](const std::vector<std::pair<std::string, std::string>>& observables, Axis axis,
                             const Fixings& fixings) {
    std::vector<Curve> curves;
    for (std::size_t mi = 0; mi < models.size(); ++mi) {
      int colour = 0;
      for (const auto& [fix_label, fix] : fixings)
        for (const auto& [name, symbol] : observables)
          curves.push_back({symbol + (fix_label.empty() ? "" : ", " + fix_label) + ", " + models[mi].name,
                            series(models[mi], name, axis, fix[0], fix[1], fix[2]), static_cast<int>(mi) + 1,
                            ++colour});
    }
    return curves;
  };
  Fixings each_bond_of_rpm_series, each_rpm_of_bond_series, each_bond_of_mu_series;
  for (double b : bonds_rpm) each_bond_of_rpm_series.push_back({"Bo " + number(b), {NAN, b, fixed.mu}});
  for (double r : rpms_bond) each_rpm_of_bond_series.push_back({number(r) + " rpm", {r, NAN, fixed.mu}});
  for (double b : bonds_mu) each_bond_of_mu_series.push_back({"Bo " + number(b), {fixed.rpm, b, NAN}});
  int figure_number = 34;
  for (double b : bonds_rpm) {
    const std::string stem = "fig" + std::to_string(figure_number) + "-local-angles-vs-froude-bo" + number(b);
    figure(dir, stem,
           "Local angles against Fr, Bo " + number(b) + " (thesis Figure " + std::to_string(figure_number) + ")", "Fr",
           "angle (degrees)", curves_of(angles, Axis::froude, {{"", {NAN, b, fixed.mu}}}));
    out.push_back({std::to_string(figure_number), stem + ".png"});
    if (figure_number < 36) ++figure_number;
  }
  figure_number = 37;
  for (double r : rpms_bond) {
    const std::string stem = "fig" + std::to_string(figure_number) + "-local-angles-vs-bond-rpm" + number(r);
    figure(dir, stem,
           "Local angles against Bo, " + number(r) + " rpm (thesis Figure " + std::to_string(figure_number) + ")", "Bo",
           "angle (degrees)", curves_of(angles, Axis::bond, {{"", {r, NAN, fixed.mu}}}));
    out.push_back({std::to_string(figure_number), stem + ".png"});
    if (figure_number < 38) ++figure_number;
  }
  struct FigureSpec {
    std::string stem, thesis, title, x_label, y_label;
    std::vector<std::pair<std::string, std::string>> observables;  // name, legend symbol
    Axis axis;
    const Fixings& curves;  // one curve per fixed value (and model)
  };
  const std::vector<std::pair<std::string, std::string>> surface = {{"surface_velocity", "v_s"}},
                                                         global = {{"angle_global_deg", "Theta"}},
                                                         plug = {{"plug_flow_depth_over_R", "plug"}},
                                                         ratio = {{"isoperimetric_ratio", "ratio"}},
                                                         fluctuations = {{"fluct_spatiotemporal_over_d", "<sigma>/d"}};
  const std::vector<FigureSpec> specs = {
      {"fig24-surface-velocity-vs-rpm", "24", "Surface velocity against rpm (the profiles' d/R = 0, thesis Figure 24)",
       "rpm", "|surface velocity| (m/s)", surface, Axis::rpm, each_bond_of_rpm_series},
      {"fig26-surface-velocity-vs-bond", "26", "Surface velocity against Bo (thesis Figures 24(b,c), 26)", "Bo",
       "|surface velocity| (m/s)", surface, Axis::bond, each_rpm_of_bond_series},
      {"fig24-flowing-layer-vs-froude",
       "24(a)",
       "Flowing-layer depth against Fr (thesis Figure 24(a), dashes)",
       "Fr",
       "flowing-layer depth d/R",
       {{"flowing_layer_depth_over_R", "depth"}},
       Axis::froude,
       each_bond_of_rpm_series},
      {"fig29-plug-flow-vs-froude", "29", "Plug-flow depth against Fr (thesis Figure 29)", "Fr", "plug-flow depth d/R",
       plug, Axis::froude, each_bond_of_rpm_series},
      {"fig30-plug-flow-vs-bond", "30", "Plug-flow depth against Bo (thesis Figure 30)", "Bo", "plug-flow depth d/R",
       plug, Axis::bond, each_rpm_of_bond_series},
      {"fig39-global-angle-vs-froude", "39, 41", "Global angle against Fr (thesis Figures 39, 41)", "Fr",
       "global angle (degrees)", global, Axis::froude, each_bond_of_rpm_series},
      {"fig42-global-angle-vs-bond", "42", "Global angle against Bo (thesis Figure 42)", "Bo", "global angle (degrees)",
       global, Axis::bond, each_rpm_of_bond_series},
      {"fig43-44-local-angles-vs-mu", "43, 44", "Local angles against mu, 30 rpm (thesis Figures 43, 44)", "mu",
       "angle (degrees)", angles, Axis::mu, each_bond_of_mu_series},
      {"fig45-global-angle-vs-mu", "45", "Global angle against mu, 30 rpm (thesis Figure 45)", "mu",
       "global angle (degrees)", global, Axis::mu, each_bond_of_mu_series},
      {"fig47-isoperimetric-vs-froude", "47", "Isoperimetric ratio against Fr (thesis Figure 47)", "Fr",
       "isoperimetric ratio 4 pi A / L^2", ratio, Axis::froude, each_bond_of_rpm_series},
      {"fig48-isoperimetric-vs-bond", "48", "Isoperimetric ratio against Bo (thesis Figure 48)", "Bo",
       "isoperimetric ratio 4 pi A / L^2", ratio, Axis::bond, each_rpm_of_bond_series},
      {"fig51-fluctuations-vs-froude", "51", "Spatio-temporal fluctuations against Fr (thesis Figure 51)", "Fr",
       "<sigma>/d", fluctuations, Axis::froude, each_bond_of_rpm_series},
      {"fig52-sigma-theta-mid-vs-froude",
       "52",
       "Fluctuation of theta_mid against Fr (thesis Figure 52)",
       "Fr",
       "sigma of theta_mid (degrees)",
       {{"fluct_theta_mid_deg", "sigma"}},
       Axis::froude,
       each_bond_of_rpm_series},
      {"fig55-fluctuations-vs-bond", "55", "Spatio-temporal fluctuations against Bo (thesis Figure 55)", "Bo",
       "<sigma>/d", fluctuations, Axis::bond, each_rpm_of_bond_series},
  };
  for (const auto& s : specs) {
    std::vector<Curve> curves = curves_of(s.observables, s.axis, s.curves);
    if (s.stem == "fig39-global-angle-vs-froude")
      // Figure 41: the cohesive Dury model fitted to each model's points (as claim 14).
      for (const auto& m : models) {
        const auto points = dury_points(m, fixed, drum_radius);
        if (points.size() < 3) continue;
        DuryFit fit;
        try {
          fit = fit_dury(points);
        } catch (const std::exception&) {
          continue;
        }
        int colour = 0;
        for (double b : bonds_rpm) {
          Curve c{"Dury model, Bo " + number(b) + ", " + m.name + " (c = " + number(fit.c) + " s/m^2)",
                  {},
                  1,
                  ++colour,
                  true};
          for (int k = 0; k <= 40; ++k) {
            const double rpm = 2.5 * k + 5;
            const double omega = rpm * 2 * std::numbers::pi / 60;
            const DuryPoint q{omega, drum_radius, b, fixed.mu, 0.0};
            c.samples.push_back({omega * omega * drum_radius / gravity, dury_angle_deg(fit.c, q), 0.0, nullptr});
          }
          curves.push_back(std::move(c));
        }
      }
    figure(dir, s.stem, s.title, s.x_label, s.y_label, curves);
    out.push_back({s.thesis, s.stem + ".png"});
  }
  // Velocity profiles: against rpm at each Bo (Figure 24), against Bo (26), against mu (27).
  const auto profiles = [&](const std::function<bool(const GridPoint&)>& keep,
                            const std::function<std::string(const GridPoint&)>& name) {
    std::vector<std::pair<std::string, const Configuration*>> list;
    for (const auto& m : models)
      for (const auto& p : m.points)
        if (keep(p)) list.push_back({name(p) + ", " + m.name, p.c});
    return list;
  };
  for (double b : bonds_rpm) {
    const std::string stem = "fig24-profiles-vs-rpm-bo" + number(b);
    profile_figure(dir, stem, "Velocity profiles, Bo " + number(b) + " (thesis Figure 24)",
                   profiles([&](const GridPoint& p) { return same(p.bond, b) && same(p.mu, fixed.mu); },
                            [](const GridPoint& p) { return number(p.rpm) + " rpm"; }));
    out.push_back({"24", stem + ".png"});
  }
  for (double r : rpms_bond) {
    const std::string stem = "fig26-profiles-vs-bond-rpm" + number(r);
    profile_figure(dir, stem, "Velocity profiles, " + number(r) + " rpm (thesis Figure 26)",
                   profiles([&](const GridPoint& p) { return same(p.rpm, r) && same(p.mu, fixed.mu); },
                            [](const GridPoint& p) { return "Bo " + number(p.bond); }));
    out.push_back({"26", stem + ".png"});
  }
  for (double b : bonds_mu) {
    const std::string stem = "fig27-profiles-vs-mu-bo" + number(b);
    profile_figure(dir, stem, "Velocity profiles against mu, Bo " + number(b) + " (thesis Figure 27)",
                   profiles([&](const GridPoint& p) { return same(p.rpm, fixed.rpm) && same(p.bond, b) && p.mu > 0; },
                            [](const GridPoint& p) { return "mu " + number(p.mu); }));
    out.push_back({"27", stem + ".png"});
  }
  return out;
}

}  // namespace

namespace {

// Which grid configurations a stand-in replaced, and what its numerics moved where both ran.
void write_stand_ins(std::ostream& md, const Study& stand_ins, const std::vector<StandInRecord>& records) {
  int used = 0;
  for (const auto& r : records) used += r.used;
  md << "\n## Stand-ins (" << stand_ins.file.filename().string() << ")\n\n"
     << used << " of the grid's configurations that stopped at a fault are judged on a stand-in instead: the same "
     << "law, rpm, Bo and mu, run with the numerics below (`" << stand_ins.file.filename().string()
     << "`, run into `stand-ins/`). Where both completed, the offset (stand-in minus grid, with its standard "
        "uncertainty) is what the stand-in's numerics move: read a used stand-in's values with it.\n\n"
     << "| model | configuration | stand-in's numerics | grid's run | stand-in's run | used | offset where both "
        "completed |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const auto& r : records) {
    std::string offsets;
    for (const auto& t : r.offsets)
      offsets += (offsets.empty() ? "" : "<br>") + t.what + " " + number(t.value) + " ± " + number(t.uncertainty, 2);
    md << "| " << escaped(r.model) << " | " << r.where << " | " << escaped(r.numerics) << " | " << escaped(r.grid)
       << " | " << escaped(r.stand_in) << " | " << (r.used ? "**yes**" : "no") << " | " << offsets << " |\n";
  }
}

ThesisClaims evaluate_models(const std::vector<Model>& models, const Fixed& fixed, const Scene& base) {
  ThesisClaims out;
  for (const auto& m : models) out.models.push_back(m.name);
  for (const auto& t : claim_texts()) {
    ClaimRow row{t.id, t.section, t.figures, t.quote_fr, t.quote_en, t.criterion, {}};
    for (const auto& m : models) row.per_model.push_back(evaluate(t.id, m, fixed, base));
    out.rows.push_back(std::move(row));
  }
  return out;
}

}  // namespace

ThesisClaims evaluate_thesis_claims(const Study& study, const StudyAnalysis& analysis, const StandIns& stand_ins) {
  const Scene base = base_scene(study);
  auto models = models_of(analysis, base);
  auto records = apply_stand_ins(models, study, stand_ins);
  ThesisClaims claims = evaluate_models(models, fixed_values(study, base), base);
  claims.stand_ins = std::move(records);
  return claims;
}

void write_thesis_claims(const Study& study, const StudyAnalysis& analysis, const std::filesystem::path& dir,
                         const StandIns& stand_ins) {
  std::filesystem::create_directories(dir);
  const Scene base = base_scene(study);
  const Fixed fixed = fixed_values(study, base);
  auto models = models_of(analysis, base);
  const auto records = apply_stand_ins(models, study, stand_ins);
  const ThesisClaims claims = evaluate_models(models, fixed, base);

  json j;
  j["study"] = study.name;
  j["models"] = claims.models;
  j["rows"] = json::array();
  for (const auto& r : claims.rows) {
    json row = {{"id", r.id},
                {"section", r.section},
                {"figures", r.figures},
                {"quote_fr", r.quote_fr},
                {"quote_en", r.quote_en},
                {"criterion", r.criterion}};
    row["outcomes"] = json::array();
    for (std::size_t k = 0; k < r.per_model.size(); ++k) {
      json o = {{"model", claims.models[k]}, {"verdict", verdict_text(r.per_model[k].verdict)}};
      o["tests"] = json::array();
      for (const auto& t : r.per_model[k].tests)
        o["tests"].push_back({{"what", t.what},
                              {"value", std::isfinite(t.value) ? json(t.value) : json(nullptr)},
                              {"uncertainty", std::isfinite(t.uncertainty) ? json(t.uncertainty) : json(nullptr)},
                              {"unit", t.unit},
                              {"verdict", verdict_text(t.verdict)}});
      row["outcomes"].push_back(o);
    }
    j["rows"].push_back(row);
  }
  if (stand_ins.study) {
    j["stand_ins"] = {{"study", stand_ins.study->file.filename().string()}, {"configurations", json::array()}};
    for (const auto& r : records) {
      json o = {{"model", r.model}, {"where", r.where},       {"numerics", r.numerics},
                {"grid", r.grid},   {"stand_in", r.stand_in}, {"used", r.used}};
      o["offsets"] = json::array();
      for (const auto& t : r.offsets)
        o["offsets"].push_back({{"observable", t.what},
                                {"value", t.value},
                                {"uncertainty", std::isfinite(t.uncertainty) ? json(t.uncertainty) : json(nullptr)}});
      j["stand_ins"]["configurations"].push_back(o);
    }
  }

  const auto figures = write_figures(models, fixed, base.drum->radius, base.gravity, dir);

  std::ostringstream md;
  md << "# The thesis's section 4, claim by claim: " << study.name << "\n\n";
  if (!study.description.empty()) md << study.description << "\n\n";
  int completed = 0, failed = 0, pending = 0;
  for (const auto& c : analysis.configurations)
    (c.completed() ? completed : c.status == PointStatus::pending ? pending : failed)++;
  if (pending > 0)
    md << "**A partial report**: " << pending << " of " << analysis.configurations.size()
       << " configurations have not finished (`--report-only` on an unfinished study); a claim whose tests need them "
          "is judged on the points finished so far, or not measured.\n\n";
  md << completed << " configurations completed, " << failed
     << " did not (their claims' tests lack those points). Each claim of the thesis's section 4 is quoted (French, "
        "then English), turned into tests on the study's measurements (a trend as a fitted slope with its standard "
        "uncertainty u, a level against a stated range) and judged for every friction law and dt the study ran: "
        "**holds** (every test holds beyond 2u), **does not hold** (a test is contradicted beyond 2u), **not "
        "resolved** (within 2u of the claim's boundary: longer runs or more seeds would tell), **not measured** "
        "(the study lacks the points). The definitions are in `studies/thesis_claims.hpp`; the numbers in "
        "`claims.json`.\n\n";
  md << "| # | claim | section, figures |";
  for (const auto& m : claims.models) md << " " << m << " |";
  md << " models agree? |\n|---|---|---|";
  for (std::size_t k = 0; k < claims.models.size(); ++k) md << "---|";
  md << "---|\n";
  int n = 0;
  for (const auto& r : claims.rows) {
    md << "| " << ++n << " | " << r.id << " | " << r.section << ", Fig. " << r.figures << " |";
    bool agree = true, all_measured = true;  // a column not measured neither agrees nor disagrees
    for (const auto& o : r.per_model) {
      md << " " << verdict_text(o.verdict) << " |";
      agree = agree && o.verdict == r.per_model.front().verdict;
      all_measured = all_measured && o.verdict != Verdict::not_measured;
    }
    md << " " << (r.per_model.size() < 2 || !all_measured ? "" : agree ? "yes" : "**no**") << " |\n";
  }
  if (stand_ins.study) write_stand_ins(md, *stand_ins.study, records);
  md << "\n## The claims\n\n";
  n = 0;
  for (const auto& r : claims.rows) {
    md << "### " << ++n << ". " << r.id << " (section " << r.section << ", Figure " << r.figures << ")\n\n"
       << "> " << r.quote_fr << "\n\n*" << r.quote_en << "*\n\nTest: " << r.criterion
       << "\n\n| model | verdict and numbers |\n|---|---|\n";
    for (std::size_t k = 0; k < r.per_model.size(); ++k)
      md << "| " << claims.models[k] << " | " << cell(r.per_model[k]) << " |\n";
    md << "\n";
  }
  md << "## Figures (the thesis's data figures, both models on the same axes: one dash type per model)\n\n";
  if (const auto used = std::count_if(records.begin(), records.end(), [](const auto& r) { return r.used; }))
    md << "The " << used << " stand-in configuration(s) used (\"Stand-ins\" above) are drawn on their model's curves, "
       << "in place of the grid's.\n\n";
  for (const auto& [thesis, png] : figures) md << "Thesis Figure " << thesis << ": ![](" << png << ")\n\n";
  md << "The thesis's Figures 25, 53 and 54 are snapshots: each point's own is "
        "`points/ID/run/analysis/snapshot.png`. Figures 28 (the profiles' derivatives) are drawn per point "
        "(`profile.png`).\n";

  write_file_atomically(dir / "claims.json", j.dump(1) + "\n");
  write_file_atomically(dir / "report.md", md.str());
}

}  // namespace drumdem

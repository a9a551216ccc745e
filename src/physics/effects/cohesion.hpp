#pragma once
// Cohesion (thesis §3.3.3): an attractive well between grains that do not touch,
//   F = F_c ((2 delta / p - 1)^2 - 1) along n for 0 <= delta <= p,
// zero at delta = 0 and delta = p, strongest (-F_c) at delta = p/2, with F_c = Bo m g (N) and
// range p (m, surface to surface). Only grain pairs feel it: the thesis has no wall cohesion.
#include "physics/contact_geometry.hpp"

namespace drumdem {

struct NoCohesion {
  static constexpr const char* name = "none";
  static constexpr bool acts_apart = false;
  // Pairs farther apart than this (gap, m) are never evaluated: with no cohesion only overlaps.
  double reach() const { return 0.0; }
  double normal_force(const ContactGeometry&) const { return 0.0; }
};

struct QuadraticWellCohesion {
  static constexpr const char* name = "quadratic well (thesis)";
  static constexpr bool acts_apart = true;
  double force_scale;  // F_c = Bo m g, N
  double range;        // p, m

  double reach() const { return range; }
  double normal_force(const ContactGeometry& c) const {
    const double s = 2.0 * c.gap / range - 1.0;
    return force_scale * (s * s - 1.0);
  }
};

}  // namespace drumdem

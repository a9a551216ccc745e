#pragma once
// The one force kernel. Every integrator, every verification case and every production run
// calls compute(grains, evaluation, accelerations): it finds the interacting pairs with the cell grid,
// builds each contact's geometry once, evaluates the scene's contact law on it, adds the drum
// wall through the same law, and gravity. Pairs come from a neighbour list built with the
// linked-cell grid (physics/neighbour_list.hpp). Types of the law are fixed at compile time, so an
// effect a scene does not use costs nothing here.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include "core/grains.hpp"
#include "physics/cell_grid.hpp"
#include "physics/contact_law.hpp"
#include "physics/effects/drum_wall.hpp"
#include "physics/effects/gravity.hpp"
#include "physics/evaluation.hpp"
#include "physics/neighbour_list.hpp"

namespace drumdem {

// The first contact, in one evaluation, whose overlap went beyond the allowed fraction of the
// smaller radius, or whose centres coincided. partner = -1 is the drum wall.
struct ContactFault {
  int grain = -1;
  int partner = -1;
  double gap = 0;     // m
  double radius = 0;  // the smaller radius, m
};

struct KernelSettings {
  std::optional<DrumWall> wall;
  Gravity gravity{0.0};
  double max_radius = 0;                // m, sets the cell side
  double overlap_fault_fraction = 0.2;  // an overlap above this fraction of a radius is a fault
  double skin_fraction = 0.2;           // neighbour-list skin, as a fraction of max_radius
};

template <class GrainLaw, class WallLaw>
class ForceKernel {
 public:
  using grain_law_type = GrainLaw;
  using wall_law_type = WallLaw;

  ForceKernel(GrainLaw grain_law, WallLaw wall_law, KernelSettings settings)
      : grain_law_(grain_law), wall_law_(wall_law), settings_(settings) {}

  // accelerations <- forces(grains, t) / mass, torques / inertia. No effect keeps per-contact
  // state yet, so the evaluation's kind does not change the result; the slot each pair is
  // visited with (its index in the neighbour list, the grain's own index for the wall) is where
  // such state will live.
  void compute(const Grains& g, const Evaluation& /*evaluation*/, Accelerations& acc) {
    const std::size_t n = g.size();
    acc.resize(n);
    ++evaluations_;
    fault_.reset();
    double* fx = acc.ax.data();
    double* fy = acc.ay.data();
    double* torque = acc.alpha.data();
    const double* x = g.x.data();
    const double* y = g.y.data();
    const double* vx = g.vx.data();
    const double* vy = g.vy.data();
    const double* omega = g.omega.data();
    const double* radius = g.radius.data();
    const double* mass = g.mass.data();
    const double reach = grain_law_.reach();
    const double fault_fraction = settings_.overlap_fault_fraction;

    neighbours_.update(g, reach, settings_.max_radius, settings_.skin_fraction * settings_.max_radius, bounds(g));
    neighbours_.for_each_pair([&](int i, int j, std::size_t /*slot*/) {
      const double dx = x[i] - x[j], dy = y[i] - y[j];
      const double d2 = dx * dx + dy * dy;
      const double radii = radius[i] + radius[j];
      const double interaction = radii + reach;
      if (d2 >= interaction * interaction) return;
      if (d2 == 0.0) [[unlikely]] {
        record_fault(i, j, -radii, std::min(radius[i], radius[j]));
        return;
      }
      const double d = std::sqrt(d2);
      const double inverse_d = 1.0 / d;
      const double nx = dx * inverse_d, ny = dy * inverse_d;
      const double gap = d - radii;
      if (gap < -fault_fraction * std::min(radius[i], radius[j])) [[unlikely]]
        record_fault(i, j, gap, std::min(radius[i], radius[j]));
      const double dvx = vx[i] - vx[j], dvy = vy[i] - vy[j];
      const double vn = dvx * nx + dvy * ny;
      // The spin part of the contact point's relative velocity, (R_i w_i + R_j w_j) t.
      const double spin_speed = radius[i] * omega[i] + radius[j] * omega[j];
      // Slip of the contact point (MODEL.md §2) minus its normal part (which is vn).
      const double ux = dvx + spin_speed * ny - vn * nx;
      const double uy = dvy - spin_speed * nx - vn * ny;
      const ContactGeometry c{gap, nx, ny, vn, ux, uy, mass[i] * mass[j] / (mass[i] + mass[j])};
      const ContactForce f = grain_law_.evaluate(c);
      const double force_x = f.normal * nx + f.tangential_x;
      const double force_y = f.normal * ny + f.tangential_y;
      fx[i] += force_x;
      fy[i] += force_y;
      fx[j] -= force_x;
      fy[j] -= force_y;
      if constexpr (GrainLaw::has_tangential_force) {
        // Both grains get -R (n x F_t): the contact point is at -n R_i from i and +n R_j from j.
        const double cross = nx * f.tangential_y - ny * f.tangential_x;
        torque[i] -= radius[i] * cross;
        torque[j] -= radius[j] * cross;
      }
      if constexpr (GrainLaw::has_couple) {
        torque[i] += f.couple;
        torque[j] -= f.couple;
      }
    });

    if (settings_.wall) {
      const DrumWall& wall = *settings_.wall;
      const double wall_reach = wall_law_.reach();  // 0 for every production wall law
      for (std::size_t i = 0; i < n; ++i) {
        if (!wall.touches(x[i] * x[i] + y[i] * y[i], radius[i] + wall_reach)) continue;
        const ContactGeometry c = wall.geometry(x[i], y[i], vx[i], vy[i], omega[i], radius[i], mass[i]);
        if (c.gap < -fault_fraction * radius[i]) [[unlikely]]
          record_fault(static_cast<int>(i), -1, c.gap, radius[i]);
        const ContactForce f = wall_law_.evaluate(c);
        fx[i] += f.normal * c.nx + f.tangential_x;
        fy[i] += f.normal * c.ny + f.tangential_y;
        if constexpr (WallLaw::has_tangential_force)
          torque[i] -= radius[i] * (c.nx * f.tangential_y - c.ny * f.tangential_x);
        if constexpr (WallLaw::has_couple) torque[i] += f.couple;
      }
    }

    const double g_acc = settings_.gravity.acceleration;
    const double* inverse_mass = g.inverse_mass.data();
    const double* inverse_inertia = g.inverse_inertia.data();
    for (std::size_t i = 0; i < n; ++i) {
      fx[i] *= inverse_mass[i];
      fy[i] = fy[i] * inverse_mass[i] - g_acc;
      torque[i] *= inverse_inertia[i];
    }
  }

  std::uint64_t evaluations() const { return evaluations_; }
  const std::optional<ContactFault>& fault() const { return fault_; }
  const GrainLaw& grain_law() const { return grain_law_; }
  const WallLaw& wall_law() const { return wall_law_; }
  const KernelSettings& settings() const { return settings_; }
  const NeighbourList& neighbours() const { return neighbours_; }

 private:
  Box bounds(const Grains& g) const {
    if (settings_.wall) {
      const double r = settings_.wall->radius;
      return {-r, -r, r, r};
    }
    // No drum: the grid follows the grains. NaN compares false and is ignored here.
    Box b{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest(),
          std::numeric_limits<double>::lowest()};
    for (std::size_t i = 0; i < g.size(); ++i) {
      b.x_min = std::min(b.x_min, g.x[i]);
      b.x_max = std::max(b.x_max, g.x[i]);
      b.y_min = std::min(b.y_min, g.y[i]);
      b.y_max = std::max(b.y_max, g.y[i]);
    }
    if (!(b.x_min <= b.x_max)) b = {0, 0, 0, 0};
    return b;
  }

  void record_fault(int i, int j, double gap, double r) {
    if (!fault_) fault_ = ContactFault{i, j, gap, r};
  }

  GrainLaw grain_law_;
  WallLaw wall_law_;
  KernelSettings settings_;
  NeighbourList neighbours_;
  std::uint64_t evaluations_ = 0;
  std::optional<ContactFault> fault_;
};

}  // namespace drumdem

#pragma once
// The state of every grain, as plain arrays (structure of arrays) so the hot loops stream
// through memory. SI units: m, m/s, rad/s, kg, kg m^2.
#include <cstddef>
#include <vector>

namespace drumdem {

struct Grains {
  std::vector<double> x, y;          // centre position, m
  std::vector<double> vx, vy;        // centre velocity, m/s
  std::vector<double> omega;         // spin about z, rad/s (counter-clockwise positive)
  std::vector<double> radius;        // m
  std::vector<double> mass;          // kg
  std::vector<double> inertia;       // moment of inertia, kg m^2
  std::vector<double> inverse_mass;  // 1/kg, cached: the integrators divide by mass every step
  std::vector<double> inverse_inertia;
  // The grain's identity: its row in the scene's grain list or fill, and in every frame. A run
  // may keep its grains in another order in memory (core/grain_order.hpp); frames, checkpoints
  // and diagnostics name a grain by its id.
  std::vector<int> id;

  std::size_t size() const { return x.size(); }

  // Every per-grain number array, for code that treats them alike (resizing, reordering); the
  // ids are apart because they are not numbers of the state.
  template <class Visit>
  void for_each_number_array(Visit&& visit) {
    for (auto* a : {&x, &y, &vx, &vy, &omega, &radius, &mass, &inertia, &inverse_mass, &inverse_inertia}) visit(*a);
  }

  void resize(std::size_t n) {
    for_each_number_array([n](std::vector<double>& a) { a.assign(n, 0.0); });
    id.resize(n);
    for (std::size_t i = 0; i < n; ++i) id[i] = static_cast<int>(i);
  }

  void add(double px, double py, double pvx, double pvy, double spin, double r, double m, double inertia_factor) {
    x.push_back(px);
    y.push_back(py);
    vx.push_back(pvx);
    vy.push_back(pvy);
    omega.push_back(spin);
    radius.push_back(r);
    mass.push_back(m);
    const double moment = inertia_factor * m * r * r;
    inertia.push_back(moment);
    inverse_mass.push_back(1.0 / m);
    inverse_inertia.push_back(1.0 / moment);
    id.push_back(static_cast<int>(id.size()));
  }
};

// Accelerations produced by the force kernel: linear (m/s^2) and angular (rad/s^2).
struct Accelerations {
  std::vector<double> ax, ay, alpha;
  void resize(std::size_t n) {
    ax.assign(n, 0.0);
    ay.assign(n, 0.0);
    alpha.assign(n, 0.0);
  }
  // n entries, their values left as they were: the kernel zeroes each block of grains on the
  // thread that then sums into it, so the lines stay in that core's cache.
  void size_to(std::size_t n) {
    ax.resize(n);
    ay.resize(n);
    alpha.resize(n);
  }
};

}  // namespace drumdem

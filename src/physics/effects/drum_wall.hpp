#pragma once
// The rotating drum wall (thesis §3.3.1): a circle of radius R centred at the origin turning
// at angular velocity omega_d. A grain touching it is a contact like any other; this builds
// its geometry so the wall goes through the same contact law as a grain pair:
//   gap = R - |r_i| - R_i, normal n = -r_i/|r_i| (from the wall towards the grain),
//   slip = v_i + omega_i x (-n R_i) + omega_d x (n R), effective mass m_i.
#include <cmath>

#include "physics/contact_geometry.hpp"

namespace drumdem {

struct DrumWall {
  double radius;            // R, m
  double angular_velocity;  // omega_d, rad/s, counter-clockwise positive
  double spin_up = 0;       // s: omega_d grows linearly from 0 at t = 0 to its value at t = spin_up

  // The wall at time t: during the spin-up its speed is omega_d t / spin_up (drum.spin_up).
  DrumWall at(double time) const {
    if (!(spin_up > 0) || time >= spin_up) return *this;
    DrumWall w = *this;
    w.angular_velocity = angular_velocity * (time > 0 ? time / spin_up : 0.0);
    return w;
  }

  // True when grain i (centre at distance^2 r2 from the axis) touches the wall.
  bool touches(double r2, double grain_radius) const {
    const double free_distance = radius - grain_radius;
    return free_distance <= 0.0 || r2 > free_distance * free_distance;
  }

  ContactGeometry geometry(double x, double y, double vx, double vy, double spin, double grain_radius,
                           double mass) const {
    const double d = std::sqrt(x * x + y * y);
    const double nx = -x / d, ny = -y / d;
    const double vn = vx * nx + vy * ny;
    // The spin part of the contact point's velocity relative to the wall, along t.
    const double spin_speed = grain_radius * spin - radius * angular_velocity;
    const double sx = vx + spin_speed * ny;
    const double sy = vy - spin_speed * nx;
    return {radius - d - grain_radius, nx, ny, vn, sx - vn * nx, sy - vn * ny, std::sqrt(mass)};
  }
  // How fast the contact normal -x/|x| turns as the grain's centre moves: the angle of n is the
  // centre's polar angle plus pi, so (x v_y - y v_x) / |x|^2 (= -v . t / |x|; the wall's own
  // turning moves no normal).
  double frame_rate(double x, double y, double vx, double vy) const { return (x * vy - y * vx) / (x * x + y * y); }
};

}  // namespace drumdem

#pragma once
// The cohesive Dury model of the dynamic angle (thesis §4.3, eqs 15-22; MODEL.md §7):
//   tan(theta_0) = (1 + f(Bo)) mu,   f(Bo) = (sqrt(pi)/2) Bo / (1 + k Bo),  k = 1 for Bo = 0, 2 for Bo >= 1,
// and the slope y' at the drum centre is the real root of
//   y'^3 - y'^2 tan(theta_0) + y' - c omega R^2 = tan(theta_0),
// with one fitted parameter c (s/m^2). The model angle is atan(y'); it grows like omega^(1/3).
#include <vector>

namespace drumdem {

struct DuryPoint {
  double omega;      // drum angular velocity, rad/s
  double radius;     // drum radius, m
  double bond;       // Bo
  double friction;   // mu
  double angle_deg;  // measured dynamic angle
};

double dury_static_tangent(double bond, double friction);
// Model dynamic angle (degrees) for parameter c.
double dury_angle_deg(double c, const DuryPoint& p);

struct DuryFit {
  double c = 0, c_uncertainty = 0;  // s/m^2
  double residual_rms_deg = 0;
  int points = 0;
};

// Nonlinear least squares on the angles (GSL multifit_nlinear, trust region).
// Throws with fewer than 2 points.
DuryFit fit_dury(const std::vector<DuryPoint>& points, double initial_c = 1.0);

}  // namespace drumdem

#include "measure/dury.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_poly.h>

namespace drumdem {

double dury_static_tangent(double bond, double friction) {
  const double k = bond < 1.0 ? 1.0 : 2.0;
  const double f = 0.5 * std::sqrt(std::numbers::pi) * bond / (1.0 + k * bond);
  return (1.0 + f) * friction;
}

double dury_angle_deg(double c, const DuryPoint& p) {
  const double t0 = dury_static_tangent(p.bond, p.friction);
  // y^3 + a y^2 + b y + e = 0 with a = -t0, b = 1, e = -(c omega R^2 + t0).
  double roots[3];
  const int n =
      gsl_poly_solve_cubic(-t0, 1.0, -(c * p.omega * p.radius * p.radius + t0), &roots[0], &roots[1], &roots[2]);
  const double slope = roots[n - 1];  // the largest real root (the only one while theta_0 < 60 deg)
  return std::atan(slope) * 180.0 / std::numbers::pi;
}

namespace {
struct Data {
  const std::vector<DuryPoint>* points;
};

int residuals(const gsl_vector* x, void* data, gsl_vector* f) {
  const auto& points = *static_cast<Data*>(data)->points;
  const double c = gsl_vector_get(x, 0);
  for (std::size_t i = 0; i < points.size(); ++i)
    gsl_vector_set(f, i, dury_angle_deg(c, points[i]) - points[i].angle_deg);
  return GSL_SUCCESS;
}
}  // namespace

DuryFit fit_dury(const std::vector<DuryPoint>& points, double initial_c) {
  if (points.size() < 2) throw std::runtime_error("the Dury fit needs at least two analysed runs");
  Data data{&points};
  gsl_multifit_nlinear_fdf fdf;
  fdf.f = residuals;
  fdf.df = nullptr;  // finite differences
  fdf.fvv = nullptr;
  fdf.n = points.size();
  fdf.p = 1;
  fdf.params = &data;
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_workspace* w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, points.size(), 1);
  gsl_vector* x = gsl_vector_alloc(1);
  gsl_vector_set(x, 0, initial_c);
  gsl_multifit_nlinear_init(x, &fdf, w);
  int info = 0;
  const int status = gsl_multifit_nlinear_driver(200, 1e-12, 1e-12, 1e-12, nullptr, nullptr, &info, w);
  DuryFit fit;
  fit.points = static_cast<int>(points.size());
  fit.c = gsl_vector_get(w->x, 0);
  gsl_matrix* covariance = gsl_matrix_alloc(1, 1);
  gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 0.0, covariance);
  double chi2 = 0;
  gsl_blas_ddot(w->f, w->f, &chi2);
  const double dof = static_cast<double>(points.size()) - 1.0;
  fit.residual_rms_deg = std::sqrt(chi2 / static_cast<double>(points.size()));
  fit.c_uncertainty = dof > 0 ? std::sqrt(gsl_matrix_get(covariance, 0, 0) * chi2 / dof) : 0.0;
  gsl_matrix_free(covariance);
  gsl_vector_free(x);
  gsl_multifit_nlinear_free(w);
  if (status != GSL_SUCCESS) throw std::runtime_error("the Dury fit did not converge");
  return fit;
}

}  // namespace drumdem

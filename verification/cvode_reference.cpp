#include "verification/cvode_reference.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "physics/kernel_factory.hpp"
#include "verification/ode_state.hpp"

namespace drumdem {

namespace {

enum class Branch { touching, well, beyond };

// A contact law whose branch is chosen by the driver, not by the sign of the gap.
template <class Law>
struct SwitchedLaw {
  static constexpr bool has_tangential_force = Law::has_tangential_force;
  static constexpr bool has_couple = Law::has_couple;
  static constexpr bool has_torque = Law::has_torque;
  // The branches are evaluated without contact state: this reference refuses a law that has
  // some (the check in cvode_reference below) rather than integrate it wrongly.
  static constexpr bool has_state = false;
  static constexpr bool needs_rolling_kinematics = false;
  static constexpr bool needs_frame_rate = false;
  static constexpr bool needs_effective_mass = Law::needs_effective_mass;
  using State = NoContactState;
  using friction_type = Frictionless;
  using rolling_type = NoRollingResistance;
  Law law;
  const Branch* branch;
  // Every pair is evaluated, so the kernel never drops one near a boundary.
  double reach() const { return 1e3; }
  ContactForce evaluate(const ContactGeometry& c) const {
    if constexpr (Law::has_state) {
      throw std::logic_error("cvode_reference: the contact law carries contact state");
    } else {
      return evaluate_stateless(c);
    }
  }
  ContactForce evaluate_stateless(const ContactGeometry& c) const requires(!Law::has_state) {
    switch (*branch) {
      case Branch::touching:
        return law.touching(c);
      case Branch::well:
        return law.apart(c);
      default:
        return {};
    }
  }
};

struct Wrap {
  const Branch* branch;
  template <class Law>
  SwitchedLaw<Law> operator()(const Law& law) const {
    return {law, branch};
  }
};

constexpr int per_grain = ode_values_per_grain;

template <class Kernel>
struct Problem {
  Kernel* kernel;
  Grains grains;
  Accelerations acc;
  const Scene* scene;
  long rhs = 0;

  void load(N_Vector y) { state_to_grains(N_VGetArrayPointer(y), grains); }
  void store(N_Vector y) const { grains_to_state(grains, N_VGetArrayPointer(y)); }
  double gap() const {
    if (scene->drum) return scene->drum->radius - std::hypot(grains.x[0], grains.y[0]) - grains.radius[0];
    return std::hypot(grains.x[0] - grains.x[1], grains.y[0] - grains.y[1]) - grains.radius[0] - grains.radius[1];
  }

  static int right_hand_side(realtype t, N_Vector y, N_Vector ydot, void* data) {
    auto* p = static_cast<Problem*>(data);
    p->load(y);
    p->kernel->compute(p->grains, Evaluation::trial(t), p->acc);
    ++p->rhs;
    state_derivative(p->grains, p->acc, N_VGetArrayPointer(ydot));
    return 0;
  }

  static int boundaries(realtype, N_Vector y, realtype* out, void* data) {
    auto* p = static_cast<Problem*>(data);
    p->load(y);
    const double gap = p->gap();
    out[0] = gap;
    out[1] = gap - (p->scene->cohesion.enabled() ? p->scene->cohesion.range : 1e300);
    return 0;
  }
};

void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("CVODE: ") + what + " failed with flag " + std::to_string(flag));
}

// Integrates the problem with CVODE; with_events: roots on the single contact's gap, and the
// branch switched at each.
template <class P>
ReferenceResult integrate(P& problem, const Scene& scene, double t_end, double tolerance, Branch* branch,
                          bool with_events, double max_step) {
  ReferenceResult result;
  const std::size_t grains = problem.grains.size();
  const bool cohesive = scene.cohesion.enabled() && !scene.drum;
  SUNContext context;
  check(SUNContext_Create(nullptr, &context), "SUNContext_Create");
  const sunindextype size = static_cast<sunindextype>(per_grain * grains);
  N_Vector y = N_VNew_Serial(size, context);
  N_Vector absolute = N_VNew_Serial(size, context);
  problem.store(y);
  double* a = N_VGetArrayPointer(absolute);
  for (sunindextype k = 0; k < size; ++k) {
    const int c = static_cast<int>(k % per_grain);
    a[k] = tolerance * (c < 2 ? 1e-6 : c < 4 ? 1e-3 : 1.0);  // m, m/s, rad/s
  }
  void* cvode = CVodeCreate(CV_ADAMS, context);
  check(CVodeInit(cvode, P::right_hand_side, 0.0, y), "CVodeInit");
  check(CVodeSVtolerances(cvode, tolerance, absolute), "CVodeSVtolerances");
  check(CVodeSetUserData(cvode, &problem), "CVodeSetUserData");
  SUNNonlinearSolver solver = SUNNonlinSol_FixedPoint(y, 0, context);
  check(CVodeSetNonlinearSolver(cvode, solver), "CVodeSetNonlinearSolver");
  check(CVodeSetMaxNumSteps(cvode, 10'000'000), "CVodeSetMaxNumSteps");
  if (max_step > 0) check(CVodeSetMaxStep(cvode, max_step), "CVodeSetMaxStep");
  if (with_events) check(CVodeRootInit(cvode, 2, P::boundaries), "CVodeRootInit");

  double t = 0;
  while (t < t_end) {
    const int flag = CVode(cvode, t_end, y, &t, CV_NORMAL);
    check(flag, "CVode");
    if (flag != CV_ROOT_RETURN) break;
    int found[2] = {0, 0};
    check(CVodeGetRootInfo(cvode, found), "CVodeGetRootInfo");
    if (found[0] < 0) *branch = Branch::touching;
    if (found[0] > 0) *branch = cohesive ? Branch::well : Branch::beyond;
    if (found[1] > 0) *branch = Branch::beyond;
    if (found[1] < 0) *branch = Branch::well;
    ++result.events;
    long steps = 0;
    CVodeGetNumSteps(cvode, &steps);  // ReInit resets the counter
    result.steps += steps;
    check(CVodeReInit(cvode, t, y), "CVodeReInit");
  }
  long steps = 0;
  CVodeGetNumSteps(cvode, &steps);
  result.steps += steps;
  problem.load(y);
  result.grains = problem.grains;
  result.rhs_evaluations = problem.rhs;
  N_VDestroy(y);
  N_VDestroy(absolute);
  SUNNonlinSolFree(solver);
  CVodeFree(&cvode);
  SUNContext_Free(&context);
  return result;
}

}  // namespace

namespace {
// The contact springs of static friction and rolling resistance are not ODE states here.
void refuse_contact_state(const Scene& scene, const char* who) {
  if (scene.contact.friction_model != FrictionModel::coulomb_slip && scene.contact.friction > 0)
    throw std::runtime_error(
        std::string(who) +
        ": the reference integrates no contact springs; give a scene with the coulomb friction model");
}
}  // namespace

ReferenceResult cvode_reference(const Scene& scene, const Grains& start, double t_end, double tolerance) {
  refuse_contact_state(scene, "cvode_reference");
  const bool pair = !scene.drum && start.size() == 2;
  const bool wall = scene.drum && start.size() == 1;
  if (!pair && !wall)
    throw std::runtime_error("cvode_reference: needs two grains without a drum, or one grain in a drum");
  Branch branch = Branch::beyond;
  ReferenceResult result;
  with_force_kernel(
      scene,
      [&](auto& kernel) {
        using P = Problem<std::decay_t<decltype(kernel)>>;
        P problem{&kernel, start, {}, &scene};
        const double gap = problem.gap();
        const bool cohesive = scene.cohesion.enabled() && pair;
        branch = gap < 0 ? Branch::touching : (cohesive && gap < scene.cohesion.range) ? Branch::well : Branch::beyond;
        result = integrate(problem, scene, t_end, tolerance, &branch, true, 0.0);
        return 0;
      },
      Wrap{&branch});
  return result;
}

ReferenceResult cvode_reference_without_events(const Scene& scene, const Grains& start, double t_end, double tolerance,
                                               double max_step) {
  refuse_contact_state(scene, "cvode_reference_without_events");
  ReferenceResult result;
  with_force_kernel(scene, [&](auto& kernel) {
    using P = Problem<std::decay_t<decltype(kernel)>>;
    P problem{&kernel, start, {}, &scene};
    result = integrate(problem, scene, t_end, tolerance, nullptr, false, max_step);
    return 0;
  });
  return result;
}

}  // namespace drumdem

#include "verification/frictional_reference.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "physics/effects/normal_damping.hpp"
#include "verification/ode_state.hpp"

namespace drumdem {

namespace {

enum class Mode { open, stick, slip };

struct Contact {
  int i = 0, j = -1;  // grains; j = -1: grain i against the drum wall
  Mode mode = Mode::open;
  double slip_sign = 0;  // s, the sign of F_t while sliding
};

// Where a contact stands: gap (m, < 0 overlapping), normal n (towards grain i), tangent
// t = (-n_y, n_x), the normal and tangential parts of the relative centre velocity, the slip u
// of the contact point along t, the centre distance, the effective mass.
struct Kinematics {
  double gap, nx, ny, tx, ty, vn, vt, slip, distance, effective_mass;
};

constexpr int per_grain = ode_values_per_grain;
constexpr int roots_per_contact = 3;  // gap, F_n, the stick/slip switch

class Problem {
 public:
  Problem(const Scene& scene, const Grains& start) : grains_(start.size()) {
    const ContactSpec& c = scene.contact;
    normal_stiffness_ = c.stiffness;
    tangential_stiffness_ = c.tangential_stiffness();
    friction_ = c.friction;
    dashpot_ = c.restitution < 1.0 ? dashpot_coefficient(c.restitution, c.stiffness) : 0.0;
    damping_ratio_ = c.tangential_damping_ratio;
    gravity_ = scene.gravity;
    if (scene.drum) {
      wall_ = true;
      drum_radius_ = scene.drum->radius;
      drum_spin_ = scene.drum->angular_velocity();
    }
    radius_ = start.radius;
    mass_ = start.mass;
    inertia_ = start.inertia;
    for (int i = 0; i < static_cast<int>(grains_); ++i)
      for (int j = i + 1; j < static_cast<int>(grains_); ++j) contacts_.push_back({i, j});
    if (wall_)
      for (int i = 0; i < static_cast<int>(grains_); ++i) contacts_.push_back({i, -1});
    kinematics_.resize(contacts_.size());
    normal_.resize(contacts_.size());
    trial_.resize(contacts_.size());
    ax_.resize(grains_);
    ay_.resize(grains_);
    alpha_.resize(grains_);
  }

  std::size_t state_size() const { return per_grain * grains_ + contacts_.size(); }
  std::size_t root_count() const { return roots_per_contact * contacts_.size(); }
  std::size_t contacts() const { return contacts_.size(); }

  // Contacts already closed at t = 0 are started as if forming at that instant (start_contact's
  // gap-0 decision): exact for the scenes here, which start every contact open or just touching.
  void initial_state(const Grains& start, double* y) {
    grains_to_state(start, y);
    for (std::size_t c = 0; c < contacts_.size(); ++c) {
      y[spring_index(c)] = 0.0;
      kinematics_[c] = kinematics_of(y, contacts_[c]);
      contacts_[c].mode = Mode::open;
    }
    for (std::size_t c = 0; c < contacts_.size(); ++c) {
      kinematics_[c] = kinematics_of(y, contacts_[c]);
      if (kinematics_[c].gap < 0.0) start_contact(c, y);
    }
  }

  // The shortest contact duration of any pair, for the step cap.
  double shortest_collision_time() const {
    const double lightest = *std::min_element(mass_.begin(), mass_.end());
    return std::numbers::pi / std::sqrt(normal_stiffness_ / (0.5 * lightest));
  }

  void right_hand_side(const double* y, double* ydot) {
    evaluate(y);
    for (std::size_t i = 0; i < grains_; ++i) {
      double* d = ydot + per_grain * i;
      const double* s = y + per_grain * i;
      d[0] = s[2];
      d[1] = s[3];
      d[2] = ax_[i];
      d[3] = ay_[i];
      d[4] = alpha_[i];
    }
    for (std::size_t c = 0; c < contacts_.size(); ++c)
      ydot[spring_index(c)] = contacts_[c].mode == Mode::stick ? kinematics_[c].slip : 0.0;
  }

  void roots(const double* y, double* g) {
    evaluate(y);
    for (std::size_t c = 0; c < contacts_.size(); ++c) {
      const Contact& contact = contacts_[c];
      double* out = g + roots_per_contact * c;
      out[0] = kinematics_[c].gap;
      if (contact.mode == Mode::open) {
        out[1] = out[2] = 1.0;
        continue;
      }
      out[1] = normal_[c];
      const double cap = friction_ * std::abs(normal_[c]);
      out[2] = contact.mode == Mode::stick ? cap - std::abs(trial_[c]) : outward_push(c);
    }
  }

  // Applies the switches CVODE located at this state; returns false if none changed a mode.
  bool switch_modes(double* y, const int* found, int& contact_changes, int& stick_slip_switches) {
    evaluate(y);
    bool changed = false;
    for (std::size_t c = 0; c < contacts_.size(); ++c) {
      Contact& contact = contacts_[c];
      const int* f = found + roots_per_contact * c;
      if (contact.mode == Mode::open && f[0] < 0) {
        start_contact(c, y);
        ++contact_changes;
        changed = true;
        continue;
      }
      if (contact.mode != Mode::open && f[0] > 0) {
        contact.mode = Mode::open;
        y[spring_index(c)] = 0.0;
        ++contact_changes;
        changed = true;
        continue;
      }
      if (f[2] >= 0) continue;
      if (contact.mode == Mode::stick) {
        contact.mode = Mode::slip;
        contact.slip_sign = std::copysign(1.0, trial_[c]);
      } else if (contact.mode == Mode::slip) {
        stick_on_cone(c, y);
      }
      ++stick_slip_switches;
      changed = true;
    }
    // A contact that opens or closes makes the accelerations jump (the dashpot's F_n jumps by
    // eta |vn|), and with them the slip -> stick function of every sliding contact, which
    // depends on them: one that is already negative after the restart would show CVODE no sign
    // change and slide on. So settle the modes before restarting. A sticking contact's own test
    // (trial force against its cap) depends on that contact alone and cannot be changed so.
    for (std::size_t pass = 0; changed && pass <= contacts_.size(); ++pass) {
      evaluate(y);
      bool settled = true;
      for (std::size_t c = 0; c < contacts_.size(); ++c)
        if (contacts_[c].mode == Mode::slip && outward_push(c) < 0.0) {
          stick_on_cone(c, y);
          ++stick_slip_switches;
          settled = false;
        }
      if (settled) break;
    }
    return changed;
  }

  std::size_t spring_index(std::size_t c) const { return per_grain * grains_ + c; }

 private:
  // A contact forming now at state y (gap 0, empty spring): it sticks unless its trial force
  // already exceeds the cap. With a dashpot both are set by the velocities, F* = -eta_t u
  // against mu eta_n |vn|; without one both start at 0 and their rates decide, k_t |u| against
  // mu k_n |vn| (left to the rootfinding, two functions starting at 0 give no sign change to
  // find). A contact that slides at onset has its spring on the cone at once (the reset rule);
  // if from there the spring would turn inwards, it sticks at once.
  void start_contact(std::size_t c, double* y) {
    Contact& contact = contacts_[c];
    y[spring_index(c)] = 0.0;
    const Kinematics& k = kinematics_[c];
    const bool slides = normal_eta(c) > 0.0
                            ? tangential_eta(c) * std::abs(k.slip) > friction_ * normal_eta(c) * std::abs(k.vn)
                            : tangential_stiffness_ * std::abs(k.slip) > friction_ * normal_stiffness_ * std::abs(k.vn);
    contact.mode = slides ? Mode::slip : Mode::stick;
    if (!slides) return;
    contact.slip_sign = -std::copysign(1.0, k.slip);  // the sign of F* either way
    evaluate(y);
    if (outward_push(c) < 0.0) stick_on_cone(c, y);
  }

  // slip -> stick: the spring where the reset rule leaves it, xi = -(F_t + eta_t u) / k_t.
  void stick_on_cone(std::size_t c, double* y) {
    Contact& contact = contacts_[c];
    contact.mode = Mode::stick;
    const double force = contact.slip_sign * friction_ * std::abs(normal_[c]);
    y[spring_index(c)] = -(force + tangential_eta(c) * kinematics_[c].slip) / tangential_stiffness_;
  }

  Kinematics kinematics_of(const double* y, const Contact& c) const {
    const double* a = y + per_grain * c.i;
    Kinematics k{};
    if (c.j >= 0) {
      const double* b = y + per_grain * c.j;
      const double dx = a[0] - b[0], dy = a[1] - b[1];
      k.distance = std::hypot(dx, dy);
      k.nx = dx / k.distance;
      k.ny = dy / k.distance;
      k.gap = k.distance - radius_[c.i] - radius_[c.j];
      const double wx = a[2] - b[2], wy = a[3] - b[3];
      k.tx = -k.ny;
      k.ty = k.nx;
      k.vn = wx * k.nx + wy * k.ny;
      k.vt = wx * k.tx + wy * k.ty;
      // The contact point of i moves by -R_i w_i t relative to its centre, that of j by +R_j w_j t.
      k.slip = k.vt - (radius_[c.i] * a[4] + radius_[c.j] * b[4]);
      k.effective_mass = mass_[c.i] * mass_[c.j] / (mass_[c.i] + mass_[c.j]);
    } else {
      k.distance = std::hypot(a[0], a[1]);
      k.nx = -a[0] / k.distance;
      k.ny = -a[1] / k.distance;
      k.gap = drum_radius_ - k.distance - radius_[c.i];
      k.tx = -k.ny;
      k.ty = k.nx;
      k.vn = a[2] * k.nx + a[3] * k.ny;
      k.vt = a[2] * k.tx + a[3] * k.ty;
      // The wall's surface moves at omega_d R along t at the contact point.
      k.slip = k.vt - (radius_[c.i] * a[4] - drum_radius_ * drum_spin_);
      k.effective_mass = mass_[c.i];
    }
    return k;
  }

  double normal_eta(std::size_t c) const { return dashpot_ * std::sqrt(kinematics_[c].effective_mass); }
  double tangential_eta(std::size_t c) const { return damping_ratio_ * normal_eta(c); }

  // Forces and accelerations at y, with each contact in its current mode.
  void evaluate(const double* y) {
    std::fill(ax_.begin(), ax_.end(), 0.0);
    std::fill(ay_.begin(), ay_.end(), 0.0);
    std::fill(alpha_.begin(), alpha_.end(), 0.0);
    for (std::size_t c = 0; c < contacts_.size(); ++c) {
      const Contact& contact = contacts_[c];
      const Kinematics& k = kinematics_[c] = kinematics_of(y, contact);
      normal_[c] = trial_[c] = 0.0;
      if (contact.mode == Mode::open) continue;
      const double normal = -normal_stiffness_ * k.gap - normal_eta(c) * k.vn;
      const double trial = -tangential_stiffness_ * y[spring_index(c)] - tangential_eta(c) * k.slip;
      const double tangential = contact.mode == Mode::stick ? trial : contact.slip_sign * friction_ * std::abs(normal);
      normal_[c] = normal;
      trial_[c] = trial;
      const double fx = normal * k.nx + tangential * k.tx, fy = normal * k.ny + tangential * k.ty;
      ax_[contact.i] += fx;
      ay_[contact.i] += fy;
      // The tangential force acts at the contact point, -R n from each centre: torque -R F_t.
      alpha_[contact.i] -= radius_[contact.i] * tangential;
      if (contact.j >= 0) {
        ax_[contact.j] -= fx;
        ay_[contact.j] -= fy;
        alpha_[contact.j] -= radius_[contact.j] * tangential;
      }
    }
    for (std::size_t i = 0; i < grains_; ++i) {
      ax_[i] /= mass_[i];
      ay_[i] = ay_[i] / mass_[i] - gravity_;
      alpha_[i] /= inertia_[i];
    }
  }

  // While sliding: how fast the unconstrained trial force would leave the cone,
  // s (-k_t u - eta_t du/dt) - mu d|F_n|/dt; the contact sticks again when this turns negative.
  // The rates follow from the accelerations of evaluate() and the turning of n and t.
  double outward_push(std::size_t c) const {
    const Contact& contact = contacts_[c];
    const Kinematics& k = kinematics_[c];
    double normal_rate = 0, slip_rate = 0;  // d(vn)/dt, du/dt
    if (contact.j >= 0) {
      const double rx = ax_[contact.i] - ax_[contact.j], ry = ay_[contact.i] - ay_[contact.j];
      normal_rate = rx * k.nx + ry * k.ny + k.vt * k.vt / k.distance;
      slip_rate = rx * k.tx + ry * k.ty - k.vt * k.vn / k.distance -
                  (radius_[contact.i] * alpha_[contact.i] + radius_[contact.j] * alpha_[contact.j]);
    } else {
      const double rx = ax_[contact.i], ry = ay_[contact.i];
      normal_rate = rx * k.nx + ry * k.ny - k.vt * k.vt / k.distance;
      slip_rate = rx * k.tx + ry * k.ty + k.vt * k.vn / k.distance - radius_[contact.i] * alpha_[contact.i];
    }
    const double force_rate = -normal_stiffness_ * k.vn - normal_eta(c) * normal_rate;  // dF_n/dt
    const double trial_rate = -tangential_stiffness_ * k.slip - tangential_eta(c) * slip_rate;
    return contact.slip_sign * trial_rate - friction_ * std::copysign(1.0, normal_[c]) * force_rate;
  }

  std::size_t grains_;
  double normal_stiffness_ = 0, tangential_stiffness_ = 0, friction_ = 0, dashpot_ = 0, damping_ratio_ = 0;
  double gravity_ = 0, drum_radius_ = 0, drum_spin_ = 0;
  bool wall_ = false;
  std::vector<double> radius_, mass_, inertia_;
  std::vector<Contact> contacts_;
  std::vector<Kinematics> kinematics_;
  std::vector<double> normal_, trial_, ax_, ay_, alpha_;
};

void check(int flag, const char* what) {
  if (flag < 0)
    throw std::runtime_error(std::string("CVODE (frictional reference): ") + what + " failed with flag " +
                             std::to_string(flag));
}

int right_hand_side(realtype, N_Vector y, N_Vector ydot, void* data) {
  static_cast<Problem*>(data)->right_hand_side(N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  return 0;
}

int root_functions(realtype, N_Vector y, realtype* g, void* data) {
  static_cast<Problem*>(data)->roots(N_VGetArrayPointer(y), g);
  return 0;
}

void refuse_unmodelled(const Scene& scene) {
  const char* who = "cvode_frictional_reference: ";
  if (scene.contact.friction_model != FrictionModel::cundall_strack)
    throw std::runtime_error(std::string(who) + "needs contact.friction_model = cundall-strack");
  if (scene.rolling.enabled()) throw std::runtime_error(std::string(who) + "does not model rolling resistance");
  if (scene.cohesion.enabled()) throw std::runtime_error(std::string(who) + "does not model cohesion");
  if (scene.contact.clip_attractive) throw std::runtime_error(std::string(who) + "does not model a clipped dashpot");
}

}  // namespace

FrictionalReferenceResult cvode_frictional_reference(const Scene& scene, const Grains& start, double t_end,
                                                     double tolerance) {
  refuse_unmodelled(scene);
  Problem problem(scene, start);
  FrictionalReferenceResult result;
  SUNContext context;
  check(SUNContext_Create(nullptr, &context), "SUNContext_Create");
  const auto size = static_cast<sunindextype>(problem.state_size());
  N_Vector y = N_VNew_Serial(size, context);
  N_Vector absolute = N_VNew_Serial(size, context);
  double* state = N_VGetArrayPointer(y);
  problem.initial_state(start, state);
  double* a = N_VGetArrayPointer(absolute);
  const std::size_t grain_values = per_grain * start.size();
  for (std::size_t k = 0; k < problem.state_size(); ++k) {
    const std::size_t c = k % per_grain;
    // m, m/s, rad/s for the grains; m for the springs (micrometres in these scenes).
    a[k] = k >= grain_values ? tolerance * 1e-6 : tolerance * (c < 2 ? 1e-6 : c < 4 ? 1e-3 : 1.0);
  }
  void* cvode = CVodeCreate(CV_ADAMS, context);
  check(CVodeInit(cvode, right_hand_side, 0.0, y), "CVodeInit");
  check(CVodeSVtolerances(cvode, tolerance, absolute), "CVodeSVtolerances");
  check(CVodeSetUserData(cvode, &problem), "CVodeSetUserData");
  SUNNonlinearSolver solver = SUNNonlinSol_FixedPoint(y, 0, context);
  check(CVodeSetNonlinearSolver(cvode, solver), "CVodeSetNonlinearSolver");
  check(CVodeSetMaxNumSteps(cvode, 10'000'000), "CVodeSetMaxNumSteps");
  // A contact that opened and closed again within one step would go unseen by the rootfinding.
  check(CVodeSetMaxStep(cvode, problem.shortest_collision_time() / 20), "CVodeSetMaxStep");
  check(CVodeRootInit(cvode, static_cast<int>(problem.root_count()), root_functions), "CVodeRootInit");

  std::vector<int> found(problem.root_count());
  double t = 0;
  long restarts = 0;
  while (t < t_end) {
    const int flag = CVode(cvode, t_end, y, &t, CV_NORMAL);
    check(flag, "CVode");
    if (flag != CV_ROOT_RETURN) break;
    check(CVodeGetRootInfo(cvode, found.data()), "CVodeGetRootInfo");
    problem.switch_modes(state, found.data(), result.contact_changes, result.stick_slip_switches);
    if (++restarts > 1'000'000) throw std::runtime_error("cvode_frictional_reference: more than 1e6 restarts");
    long steps = 0;
    CVodeGetNumSteps(cvode, &steps);  // ReInit resets the counter
    result.steps += steps;
    check(CVodeReInit(cvode, t, y), "CVodeReInit");
  }
  long steps = 0;
  CVodeGetNumSteps(cvode, &steps);
  result.steps += steps;
  result.grains = start;
  state_to_grains(state, result.grains);
  result.springs.assign(state + grain_values, state + problem.state_size());
  N_VDestroy(y);
  N_VDestroy(absolute);
  SUNNonlinSolFree(solver);
  CVodeFree(&cvode);
  SUNContext_Free(&context);
  return result;
}

}  // namespace drumdem

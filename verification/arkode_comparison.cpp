#include "verification/arkode_comparison.hpp"

#include <stdexcept>
#include <string>

#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>

#include "physics/kernel_factory.hpp"

namespace drumdem {

namespace {

template <class Kernel>
struct System {
  Kernel* kernel;
  Grains grains;
  Accelerations acc;

  static int right_hand_side(realtype t, N_Vector y, N_Vector ydot, void* data) {
    auto* s = static_cast<System*>(data);
    const double* v = N_VGetArrayPointer(y);
    Grains& g = s->grains;
    for (std::size_t i = 0; i < g.size(); ++i) {
      g.x[i] = v[5 * i];
      g.y[i] = v[5 * i + 1];
      g.vx[i] = v[5 * i + 2];
      g.vy[i] = v[5 * i + 3];
      g.omega[i] = v[5 * i + 4];
    }
    s->kernel->compute(g, t, s->acc);
    double* d = N_VGetArrayPointer(ydot);
    for (std::size_t i = 0; i < g.size(); ++i) {
      d[5 * i] = g.vx[i];
      d[5 * i + 1] = g.vy[i];
      d[5 * i + 2] = s->acc.ax[i];
      d[5 * i + 3] = s->acc.ay[i];
      d[5 * i + 4] = s->acc.alpha[i];
    }
    return 0;
  }
};

void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("ARKODE: ") + what + " failed with flag " + std::to_string(flag));
}

}  // namespace

Grains arkode_forward_euler(const Scene& scene, const Grains& start, long steps) {
  Grains out = start;
  with_force_kernel(scene, [&](auto& kernel) {
    using S = System<std::decay_t<decltype(kernel)>>;
    S system{&kernel, start, {}};
    SUNContext context;
    check(SUNContext_Create(nullptr, &context), "SUNContext_Create");
    const sunindextype size = static_cast<sunindextype>(5 * start.size());
    N_Vector y = N_VNew_Serial(size, context);
    double* v = N_VGetArrayPointer(y);
    for (std::size_t i = 0; i < start.size(); ++i) {
      v[5 * i] = start.x[i];
      v[5 * i + 1] = start.y[i];
      v[5 * i + 2] = start.vx[i];
      v[5 * i + 3] = start.vy[i];
      v[5 * i + 4] = start.omega[i];
    }
    void* erk = ERKStepCreate(S::right_hand_side, 0.0, y, context);
    check(ERKStepSetUserData(erk, &system), "ERKStepSetUserData");
    realtype c[1] = {0.0}, A[1] = {0.0}, b[1] = {1.0};
    ARKodeButcherTable euler = ARKodeButcherTable_Create(1, 1, 0, c, A, b, nullptr);
    check(ERKStepSetTable(erk, euler), "ERKStepSetTable");
    check(ERKStepSetFixedStep(erk, scene.integrator.dt), "ERKStepSetFixedStep");
    check(ERKStepSetMaxNumSteps(erk, steps + 10), "ERKStepSetMaxNumSteps");
    double t = 0;
    for (long k = 0; k < steps; ++k)
      check(ERKStepEvolve(erk, 1e300, y, &t, ARK_ONE_STEP), "ERKStepEvolve");
    for (std::size_t i = 0; i < start.size(); ++i) {
      out.x[i] = v[5 * i];
      out.y[i] = v[5 * i + 1];
      out.vx[i] = v[5 * i + 2];
      out.vy[i] = v[5 * i + 3];
      out.omega[i] = v[5 * i + 4];
    }
    ARKodeButcherTable_Free(euler);
    N_VDestroy(y);
    ERKStepFree(&erk);
    SUNContext_Free(&context);
    return 0;
  });
  return out;
}

}  // namespace drumdem

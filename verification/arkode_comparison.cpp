#include "verification/arkode_comparison.hpp"

#include <stdexcept>
#include <string>

#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>

#include "physics/kernel_factory.hpp"
#include "verification/ode_state.hpp"

namespace drumdem {

namespace {

template <class Kernel>
struct System {
  Kernel* kernel;
  Grains grains;
  Accelerations acc;

  static int right_hand_side(realtype t, N_Vector y, N_Vector ydot, void* data) {
    auto* s = static_cast<System*>(data);
    state_to_grains(N_VGetArrayPointer(y), s->grains);
    s->kernel->compute(s->grains, Evaluation::trial(t), s->acc);
    state_derivative(s->grains, s->acc, N_VGetArrayPointer(ydot));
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
    const sunindextype size = static_cast<sunindextype>(ode_values_per_grain * start.size());
    N_Vector y = N_VNew_Serial(size, context);
    grains_to_state(start, N_VGetArrayPointer(y));
    void* erk = ERKStepCreate(S::right_hand_side, 0.0, y, context);
    check(ERKStepSetUserData(erk, &system), "ERKStepSetUserData");
    realtype c[1] = {0.0}, A[1] = {0.0}, b[1] = {1.0};
    ARKodeButcherTable euler = ARKodeButcherTable_Create(1, 1, 0, c, A, b, nullptr);
    check(ERKStepSetTable(erk, euler), "ERKStepSetTable");
    check(ERKStepSetFixedStep(erk, scene.integrator.dt), "ERKStepSetFixedStep");
    check(ERKStepSetMaxNumSteps(erk, steps + 10), "ERKStepSetMaxNumSteps");
    double t = 0;
    for (long k = 0; k < steps; ++k) check(ERKStepEvolve(erk, 1e300, y, &t, ARK_ONE_STEP), "ERKStepEvolve");
    state_to_grains(N_VGetArrayPointer(y), out);
    ARKodeButcherTable_Free(euler);
    N_VDestroy(y);
    ERKStepFree(&erk);
    SUNContext_Free(&context);
    return 0;
  });
  return out;
}

}  // namespace drumdem

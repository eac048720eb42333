#include "engine/adjust/integrators.h"

namespace sorter::engine {

const char* IntegratorName(Integrator i) {
  switch (i) {
    case Integrator::kForwardEuler: return "forward_euler";
    case Integrator::kHeun: return "heun";
    case Integrator::kRungeKutta4: return "rk4";
    case Integrator::kDormandPrince45: return "dopri45";
  }
  return "unknown";
}

bool ParseIntegrator(const std::string& name, Integrator* out) {
  for (Integrator i : {Integrator::kForwardEuler, Integrator::kHeun, Integrator::kRungeKutta4,
                       Integrator::kDormandPrince45}) {
    if (name == IntegratorName(i)) {
      *out = i;
      return true;
    }
  }
  return false;
}

int IntegratorOrder(Integrator i) {
  switch (i) {
    case Integrator::kForwardEuler: return 1;
    case Integrator::kHeun: return 2;
    case Integrator::kRungeKutta4: return 4;
    case Integrator::kDormandPrince45: return 5;
  }
  return 0;
}

}  // namespace sorter::engine

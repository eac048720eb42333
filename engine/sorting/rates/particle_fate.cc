#include "engine/sorting/rates/particle_fate.h"

namespace sorter::engine::sorting {

const char* ParticleClassName(ParticleClass cls) {
  switch (cls) {
    case ParticleClass::kAccept: return "accept";
    case ParticleClass::kReject: return "reject";
  }
  return "unknown";
}

const char* FateName(Fate fate) {
  switch (fate) {
    case Fate::kAcceptContainer: return "accept_container";
    case Fate::kRejectContainer: return "reject_container";
    case Fate::kLost: return "lost";
    case Fate::kInFlight: return "in_flight";
  }
  return "unknown";
}

}  // namespace sorter::engine::sorting

// What a sorting run finally says about each particle (PHYSICS.md §5 "Fates"): its class
// (what the sorter should do with it) and where it ended up.
#pragma once

#include <cstdint>

namespace sorter::engine::sorting {

// Every material is accept or reject (seed §6.2: sand-lime brick is reject).
enum class ParticleClass { kAccept = 0, kReject = 1 };
inline constexpr int kParticleClassCount = 2;

enum class Fate {
  kAcceptContainer = 0,  // passed the jets and landed in the accept (pass-through) container
  kRejectContainer = 1,  // was deflected into the reject container
  kLost = 2,             // missed both containers (left the domain elsewhere)
  kInFlight = 3,         // had no fate when the run ended; excluded from every rate
};
inline constexpr int kFateCount = 4;

const char* ParticleClassName(ParticleClass cls);  // "accept", "reject"
const char* FateName(Fate fate);  // "accept_container", "reject_container", "lost", "in_flight"

struct FateRecord {
  uint32_t particle = 0;
  ParticleClass cls = ParticleClass::kAccept;
  Fate fate = Fate::kInFlight;
  double mass = 0.0;  // kg
  double time = 0.0;  // s, simulated time the fate was decided
};

}  // namespace sorter::engine::sorting

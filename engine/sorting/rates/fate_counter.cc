#include "engine/sorting/rates/fate_counter.h"

#include <cmath>
#include <string>

namespace sorter::engine::sorting {
namespace {

EngineError ValidateClassAndMass(ParticleClass cls, double mass_kg) {
  if (cls != ParticleClass::kAccept && cls != ParticleClass::kReject)
    return EngineError::Invalid("fate.class: unknown value");
  if (!std::isfinite(mass_kg) || mass_kg < 0.0) return EngineError::Invalid("fate.mass: must be finite and >= 0");
  return EngineError::Ok();
}

}  // namespace

EngineError FateCounter::Record(uint32_t particle, ParticleClass cls, Fate fate, double mass_kg, double time) {
  if (recorded_.contains(particle))
    return EngineError::Invalid("fate.particle: " + std::to_string(particle) + " already has a fate");
  if (EngineError e = ValidateClassAndMass(cls, mass_kg); !e.ok()) return e;
  if (fate != Fate::kAcceptContainer && fate != Fate::kRejectContainer && fate != Fate::kLost &&
      fate != Fate::kInFlight)
    return EngineError::Invalid("fate.fate: unknown value");
  if (!std::isfinite(time)) return EngineError::Invalid("fate.time: must be finite");
  recorded_.insert(particle);
  records_.push_back(FateRecord{particle, cls, fate, mass_kg, time});
  tally_.count[static_cast<size_t>(cls)][static_cast<size_t>(fate)] += 1;
  tally_.mass[static_cast<size_t>(cls)][static_cast<size_t>(fate)] += mass_kg;
  return EngineError::Ok();
}

EngineError FateCounter::FinishInFlight(std::span<const PresentParticle> present, double time, long long* added) {
  if (added) *added = 0;
  if (!std::isfinite(time)) return EngineError::Invalid("fate.time: must be finite");
  for (const PresentParticle& p : present)
    if (EngineError e = ValidateClassAndMass(p.cls, p.mass); !e.ok()) return e;
  long long n = 0;
  for (const PresentParticle& p : present) {
    if (HasFate(p.particle)) continue;  // also skips a particle listed twice
    if (EngineError e = Record(p.particle, p.cls, Fate::kInFlight, p.mass, time); !e.ok()) return e;
    ++n;
  }
  if (added) *added = n;
  return EngineError::Ok();
}

}  // namespace sorter::engine::sorting

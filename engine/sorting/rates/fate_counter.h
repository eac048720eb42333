// Counts the fates of a sorting run (PHYSICS.md §5 "Fates"): each particle is recorded
// exactly once, with its class and mass, and the tally by class and fate is what the rates
// (sorting_rates.h) and the running estimates (rate_series.h) are computed from.
//
// Particles still in flight at the end either get Fate::kInFlight records from the caller
// or are passed to FinishInFlight, which skips those that already have a fate (a particle
// resting in a container is still in the DEM world when the run ends).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <unordered_set>
#include <vector>

#include "engine/core/engine_error.h"
#include "engine/core/state_stream.h"
#include "engine/sorting/rates/particle_fate.h"

namespace sorter::engine::sorting {

struct FateTally {
  // [class][fate], indexed by the enums' values.
  std::array<std::array<long long, kFateCount>, kParticleClassCount> count{};
  std::array<std::array<double, kFateCount>, kParticleClassCount> mass{};  // kg

  long long Count(ParticleClass cls, Fate fate) const {
    return count[static_cast<size_t>(cls)][static_cast<size_t>(fate)];
  }
  double Mass(ParticleClass cls, Fate fate) const { return mass[static_cast<size_t>(cls)][static_cast<size_t>(fate)]; }
};

// A particle present when the run ends, for FinishInFlight.
struct PresentParticle {
  uint32_t particle = 0;
  ParticleClass cls = ParticleClass::kAccept;
  double mass = 0.0;  // kg
};

class FateCounter {
 public:
  // InvalidConfig naming the field, and nothing recorded, when the particle already has a
  // fate ("fate.particle"), the class or fate is not one of the enum's values, the mass is
  // not finite and >= 0 ("fate.mass") or the time is not finite ("fate.time").
  EngineError Record(uint32_t particle, ParticleClass cls, Fate fate, double mass_kg, double time);

  // Records Fate::kInFlight at `time` for each present particle that has no fate yet.
  // All or nothing: on an invalid entry (as for Record) nothing is recorded.
  // *added (optional) = the number recorded.
  EngineError FinishInFlight(std::span<const PresentParticle> present, double time, long long* added = nullptr);

  bool HasFate(uint32_t particle) const { return recorded_.contains(particle); }
  const FateTally& tally() const { return tally_; }
  const std::vector<FateRecord>& records() const { return records_; }  // in record order

  // Checkpoints (docs/checkpoints.md): the records and the tally (the set of particles
  // with a fate is rebuilt from the records).
  void SaveState(StateWriter* out) const;
  EngineError LoadState(StateReader* in);

 private:
  std::unordered_set<uint32_t> recorded_;
  std::vector<FateRecord> records_;
  FateTally tally_;
};

}  // namespace sorter::engine::sorting

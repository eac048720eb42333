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

void FateCounter::SaveState(StateWriter* w) const {
  w->Section("fate_counter");
  w->Vector(records_, [](StateWriter& o, const FateRecord& r) {
    o.Pod(r.particle);
    o.Pod<int32_t>(static_cast<int32_t>(r.cls));
    o.Pod<int32_t>(static_cast<int32_t>(r.fate));
    o.Pod(r.mass);
    o.Pod(r.time);
  });
  for (const auto& row : tally_.count) {
    for (long long n : row) w->Pod<int64_t>(n);
  }
  for (const auto& row : tally_.mass) {
    for (double m : row) w->Pod(m);
  }
}

EngineError FateCounter::LoadState(StateReader* r) {
  std::vector<FateRecord> records;
  FateTally tally;
  if (!r->Section("fate_counter") ||
      !r->Vector(
          &records,
          [](StateReader& in, FateRecord* rec) {
            int32_t cls = 0, fate = 0;
            if (!in.Pod(&rec->particle) || !in.Pod(&cls) || !in.Pod(&fate) || !in.Pod(&rec->mass) ||
                !in.Pod(&rec->time)) {
              return false;
            }
            if (cls < 0 || cls >= kParticleClassCount || fate < 0 || fate >= kFateCount) {
              return in.Fail("a fate record holds class " + std::to_string(cls) + ", fate " + std::to_string(fate));
            }
            rec->cls = static_cast<ParticleClass>(cls);
            rec->fate = static_cast<Fate>(fate);
            return true;
          },
          4 + 2 * sizeof(int32_t) + 2 * sizeof(double))) {
    return r->error();
  }
  for (auto& row : tally.count) {
    for (long long& n : row) {
      int64_t v = 0;
      if (!r->Pod(&v)) return r->error();
      n = v;
    }
  }
  for (auto& row : tally.mass) {
    for (double& m : row) {
      if (!r->Pod(&m)) return r->error();
    }
  }
  std::unordered_set<uint32_t> recorded;
  for (const FateRecord& rec : records) {
    if (!recorded.insert(rec.particle).second) {
      r->Fail("particle " + std::to_string(rec.particle) + " has two fate records");
      return r->error();
    }
  }
  recorded_ = std::move(recorded);
  records_ = std::move(records);
  tally_ = tally;
  return EngineError::Ok();
}

}  // namespace sorter::engine::sorting

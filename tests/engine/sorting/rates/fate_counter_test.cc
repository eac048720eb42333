// The fate counter records each particle once: a second record is refused and changes
// nothing, invalid values name their field, and FinishInFlight marks only the particles
// without a fate, all or nothing.
#include "engine/sorting/rates/fate_counter.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

namespace sorter::engine::sorting {
namespace {

void ExpectInvalid(const EngineError& e, const std::string& field) {
  EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig) << e.message;
  EXPECT_NE(e.message.find(field + ":"), std::string::npos) << e.message;
}

TEST(FateCounter, RecordsEachParticleOnce) {
  FateCounter counter;
  ASSERT_TRUE(counter.Record(17, ParticleClass::kReject, Fate::kRejectContainer, 0.003, 1.25).ok());
  EXPECT_TRUE(counter.HasFate(17));
  EXPECT_FALSE(counter.HasFate(18));
  // Refused whatever the second fate, and nothing changes.
  ExpectInvalid(counter.Record(17, ParticleClass::kReject, Fate::kLost, 0.003, 1.30), "fate.particle");
  ExpectInvalid(counter.Record(17, ParticleClass::kReject, Fate::kRejectContainer, 0.003, 1.25), "fate.particle");
  EXPECT_EQ(counter.records().size(), 1u);
  EXPECT_EQ(counter.tally().Count(ParticleClass::kReject, Fate::kRejectContainer), 1);
  EXPECT_EQ(counter.tally().Count(ParticleClass::kReject, Fate::kLost), 0);
  EXPECT_EQ(counter.tally().Mass(ParticleClass::kReject, Fate::kRejectContainer), 0.003);
  const FateRecord& r = counter.records()[0];
  EXPECT_EQ(r.particle, 17u);
  EXPECT_EQ(r.cls, ParticleClass::kReject);
  EXPECT_EQ(r.fate, Fate::kRejectContainer);
  EXPECT_EQ(r.time, 1.25);
}

TEST(FateCounter, InvalidValuesNameTheFieldAndRecordNothing) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  FateCounter counter;
  ExpectInvalid(counter.Record(1, ParticleClass::kAccept, Fate::kLost, -1e-6, 0.0), "fate.mass");
  ExpectInvalid(counter.Record(1, ParticleClass::kAccept, Fate::kLost, nan, 0.0), "fate.mass");
  ExpectInvalid(counter.Record(1, ParticleClass::kAccept, Fate::kLost, 1e-3, nan), "fate.time");
  ExpectInvalid(counter.Record(1, static_cast<ParticleClass>(5), Fate::kLost, 1e-3, 0.0), "fate.class");
  ExpectInvalid(counter.Record(1, ParticleClass::kAccept, static_cast<Fate>(9), 1e-3, 0.0), "fate.fate");
  EXPECT_TRUE(counter.records().empty());
  EXPECT_FALSE(counter.HasFate(1));  // a refused record does not use up the id
  EXPECT_TRUE(counter.Record(1, ParticleClass::kAccept, Fate::kLost, 0.0, 0.0).ok());  // zero mass is allowed
}

TEST(FateCounter, FinishInFlightMarksOnlyParticlesWithoutAFate) {
  FateCounter counter;
  ASSERT_TRUE(counter.Record(1, ParticleClass::kReject, Fate::kRejectContainer, 0.002, 0.5).ok());
  const std::vector<PresentParticle> present = {
      {1, ParticleClass::kReject, 0.002},  // resting in the container: keeps its fate
      {2, ParticleClass::kReject, 0.004},
      {3, ParticleClass::kAccept, 0.001},
      {3, ParticleClass::kAccept, 0.001},  // listed twice: counted once
  };
  long long added = -1;
  ASSERT_TRUE(counter.FinishInFlight(present, 2.0, &added).ok());
  EXPECT_EQ(added, 2);
  EXPECT_EQ(counter.tally().Count(ParticleClass::kReject, Fate::kRejectContainer), 1);
  EXPECT_EQ(counter.tally().Count(ParticleClass::kReject, Fate::kInFlight), 1);
  EXPECT_EQ(counter.tally().Count(ParticleClass::kAccept, Fate::kInFlight), 1);
  EXPECT_EQ(counter.tally().Mass(ParticleClass::kReject, Fate::kInFlight), 0.004);
  EXPECT_EQ(counter.records().back().time, 2.0);
}

TEST(FateCounter, FinishInFlightIsAllOrNothing) {
  FateCounter counter;
  const std::vector<PresentParticle> present = {{1, ParticleClass::kReject, 0.002}, {2, ParticleClass::kAccept, -1.0}};
  long long added = -1;
  ExpectInvalid(counter.FinishInFlight(present, 2.0, &added), "fate.mass");
  EXPECT_EQ(added, 0);
  EXPECT_TRUE(counter.records().empty());
}

}  // namespace
}  // namespace sorter::engine::sorting

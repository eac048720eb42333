// A transport study that cannot run is refused before any step, with a message that names
// the cause: a material pair missing from the table, a template outside the sieve range, a
// step too large for the contact (naming the safe step), a warm-up that leaves no time.
#include <gtest/gtest.h>

#include "engine/dem/transport/builtin_clump_libraries.h"
#include "engine/dem/transport/transport_study.h"

namespace sorter::engine::dem {
namespace {

TransportStudyConfig Valid() {
  TransportStudyConfig c;
  c.belt_velocities = {1.1};
  c.mass_flows = {0.05};
  TransportMaterial brick;
  brick.name = "brick";
  brick.pair_code = "B";
  EXPECT_EQ(LoadBuiltinClumpLibrary("brick", &brick.library), "");
  c.materials = {brick};
  c.duration = 0.01;
  c.warmup = 0.005;
  c.sample_interval = 0.005;
  return c;
}

EngineError RunStudy(const TransportStudyConfig& c) {
  TransportStudyResult r;
  return RunTransportStudy(c, NullObserver(), &r);
}

TEST(TransportRefusal, ValidConfigRuns) {
  const EngineError e = RunStudy(Valid());
  EXPECT_TRUE(e.ok()) << e.message;
}

TEST(TransportRefusal, MissingMaterialPairIsNamed) {
  TransportStudyConfig c = Valid();
  c.dem.pairs = MaterialPairTable();
  c.dem.pairs.Set("B", "B", {0.1, 0.5, 0.01});
  c.dem.pairs.Set("B", "SW", {0.1, 0.5, 0.01});  // no brick-on-belt pair
  const EngineError e = RunStudy(c);
  EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig);
  EXPECT_NE(e.message.find("B"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("CB"), std::string::npos) << e.message;
}

TEST(TransportRefusal, TemplateOutsideTheSieveRangeIsNamed) {
  TransportStudyConfig c = Valid();
  ClumpTemplate& t = c.materials[0].library.templates[0];
  for (double& r : t.radii) r *= 3.0;  // far beyond 5.65 mm smallest dimension
  const EngineError e = RunStudy(c);
  EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig);
  EXPECT_NE(e.message.find(t.name), std::string::npos) << e.message;
}

TEST(TransportRefusal, StepTooLargeNamesTheSafeStep) {
  TransportStudyConfig c = Valid();
  c.dem.time_step = 1e-4;  // 5 steps per 0.5 ms contact; at least 20 needed
  const EngineError e = RunStudy(c);
  EXPECT_EQ(e.kind, EngineErrorKind::kNumerical);
  EXPECT_NE(e.message.find("2.5e-05"), std::string::npos) << e.message;
}

TEST(TransportRefusal, WarmupMustLeaveTimeForStatistics) {
  TransportStudyConfig c = Valid();
  c.warmup = c.duration;
  const EngineError e = RunStudy(c);
  EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig);
  EXPECT_NE(e.message.find("warmup"), std::string::npos) << e.message;
}

TEST(TransportRefusal, MassFractionsMustSumToOne) {
  TransportStudyConfig c = Valid();
  c.materials[0].mass_fraction = 0.5;
  const EngineError e = RunStudy(c);
  EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig);
  EXPECT_NE(e.message.find("sum to 1"), std::string::npos) << e.message;
}

}  // namespace
}  // namespace sorter::engine::dem

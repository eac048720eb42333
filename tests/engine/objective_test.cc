#include "engine/adjust/objective.h"

#include <gtest/gtest.h>

#include "engine/adjust/adjustment_study.h"
#include "engine/adjust/seed_materials.h"

namespace sorter::engine {
namespace {

AdjustmentModel SeedModel(double v) {
  AdjustmentStudyConfig c;
  c.materials = SeedMaterials();
  return MakeAdjustmentModel(c, c.materials[1], v);
}

TEST(PlaceSorter, InitialArrangementClearsTheUndeflectedPathsAt1p1) {
  // PHYSICS.md §1: the initial guess must not already intersect the undeflected
  // trajectories at 1.1 m/s.
  const AdjustmentModel m = SeedModel(1.1);
  const PlacedSorter p = PlaceSorter(m, {});
  EXPECT_EQ(p.violation, 0.0);
  EXPECT_TRUE(p.reaches_jet);
  EXPECT_TRUE(p.crosses_axis);
  EXPECT_GT(p.edge_x, 0.0);
  EXPECT_NEAR(p.axis_distance, 0.03, 0.01);
}

TEST(PlaceSorter, AContainerOnTheUndeflectedPathIsInfeasible) {
  // The trivial "solution" the seed's constraint rules out: catch the undeflected paths.
  AdjustmentModel m = SeedModel(1.1);
  m.reject.z = -0.12;
  m.reject.x = 0.13;  // the 1.1 m/s parabola passes z = -0.07 at x = 0.13
  const PlacedSorter p = PlaceSorter(m, {});
  EXPECT_GT(p.violation, 0.0);
  EXPECT_GT(EvaluateGeometry(m, p).penalty, m.penalties.infeasible);
}

TEST(EvaluateGeometry, PermanentJetSendsAllTwelveIntoTheInitialOpening) {
  // The initial arrangement (README, "Initial arrangement") is the optimiser's starting
  // point, sized for particles as they are and the sonic source it was chosen with: then all
  // twelve reach its opening. The envelope's extremes (the heaviest mass with the smallest
  // area) and the stronger momentum-equivalent jet need the optimised geometry; the study's
  // tests check that (adjustment_study_test.cc).
  AdjustmentStudyConfig c;
  c.materials = SeedMaterials();
  c.materials[1].pairing = RepresentativePairing::kPhysical;
  c.jet.source = JetSourceModel::kSonicAtAmbientDensity;
  const AdjustmentModel m = MakeAdjustmentModel(c, c.materials[1], 1.1);
  const PlacedSorter p = PlaceSorter(m, {});
  const Evaluation e = EvaluateGeometry(m, p);
  EXPECT_EQ(e.crossed, 12);
  EXPECT_FALSE(e.numerical_failure);
  EXPECT_GT(e.objective, 0.0);
}

TEST(EvaluateTiming, ShorterPulsesCostLessUntilPathsMissTheWindow) {
  const AdjustmentModel m = SeedModel(1.1);
  const PlacedSorter p = PlaceSorter(m, {});
  const Evaluation long_pulse = EvaluateTiming(m, p, {0.02, 0.0});
  const Evaluation no_pulse = EvaluateTiming(m, p, {1e-6, 0.0});
  EXPECT_LT(no_pulse.in_window, 12);  // a pulse of a microsecond deflects nothing
  EXPECT_GT(no_pulse.objective, long_pulse.objective);
}

TEST(MeanDeflectionAngle, IsZeroWithoutJet) {
  const AdjustmentModel m = SeedModel(1.1);
  const PlacedSorter p = PlaceSorter(m, {});
  const Timing never{1e-9, 0.5};  // opens after the particles have gone
  EXPECT_NEAR(MeanDeflectionAngleDeg(m, FlyAll(m, p, &never)), 0.0, 1e-9);
  EXPECT_GT(MeanDeflectionAngleDeg(m, FlyAll(m, p, nullptr)), 5.0);
}

}  // namespace
}  // namespace sorter::engine

namespace sorter::engine {
namespace {

TEST(CheckStepStability, RefusesAStepBeyondTheDragRelaxationAndNamesTheSafeOne) {
  AdjustmentStudyConfig c;
  c.materials = SeedMaterials();
  // The seed's envelope pairs the lightest mass with the largest area: it relaxes to the
  // jet's speed in ~0.2 ms, so RK4 at 1 ms is refused, and the default step is the stable
  // one rounded down (PHYSICS.md §6: the study reports the integrator's cost, it does not
  // run an unstable step).
  c.integration = {Integrator::kRungeKutta4, 1e-3, 0, 0};
  EXPECT_EQ(CheckStepStability(c).kind, EngineErrorKind::kNumerical);
  c.integration.time_step = DefaultTimeStep(c);
  EXPECT_LT(c.integration.time_step, 1e-3);
  EXPECT_GE(c.integration.time_step, 0.5 * StableTimeStep(c));
  EXPECT_TRUE(CheckStepStability(c).ok());
  c.integration.time_step = 0.0;  // = the default step
  EXPECT_TRUE(CheckStepStability(c).ok());
  // With the physical pairing the lightest particle is no flake of the largest area: 1 ms is stable.
  for (MaterialSpec& m : c.materials) m.pairing = RepresentativePairing::kPhysical;
  c.integration = {Integrator::kRungeKutta4, 1e-3, 0, 0};
  EXPECT_TRUE(CheckStepStability(c).ok());
  EXPECT_EQ(DefaultTimeStep(c), 1e-3);
  for (MaterialSpec& m : c.materials) m.pairing = RepresentativePairing::kEnvelope;
  c.integration = {Integrator::kForwardEuler, 1e-2, 0, 0};
  const EngineError e = CheckStepStability(c);
  EXPECT_EQ(e.kind, EngineErrorKind::kNumerical);
  EXPECT_NE(e.message.find("at most"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("integration.time_step"), std::string::npos) << e.message;
  c.integration = {Integrator::kForwardEuler, 1e-4, 0, 0};  // the seed's setting
  EXPECT_TRUE(CheckStepStability(c).ok());
  c.integration = {Integrator::kDormandPrince45, 1e-2, 1e-6, 1e-9};
  EXPECT_TRUE(CheckStepStability(c).ok());
  // The run refuses before it starts.
  AdjustmentStudyResult r;
  c.integration = {Integrator::kForwardEuler, 1e-2, 0, 0};
  EXPECT_EQ(RunAdjustmentStudy(c, NullObserver(), &r).kind, EngineErrorKind::kNumerical);
}

}  // namespace
}  // namespace sorter::engine

// The three calibration experiments respond to the parameter each is meant to measure
// (seed Appendix A): a pile's angle grows with sliding friction, a drum's angle with its
// speed, the far box's share of a plate impact with the COR. Small beds of single spheres
// at 20 steps per contact (the engine's coarsest legal step) keep the binary well under
// 90 s on one core; each case runs three values with one fixed seed, so the outcome is
// bit-reproducible and the margins below are against the measured values, not luck.
//
// Spheres roll where clumps lock, so the spheres get a rolling friction of 0.1 (our
// choice; Tab. 1's 0.02 lets a sphere pile flatten to one layer) and the pile's floor is
// covered with the material itself ("SB": a lab glues a layer of the sample to the base).
#include <gtest/gtest.h>

#include <cstdio>

#include "engine/dem/calibration/calibration_run.h"
#include "engine/dem/calibration/parameter_range.h"
#include "engine/dem/calibration/plate_impact.h"
#include "engine/dem/calibration/rotating_drum.h"
#include "engine/dem/calibration/static_repose.h"

namespace sorter::engine::dem {
namespace {

constexpr double kCoarseStep = 2.5e-5;  // s, t_c / 20

TEST(StaticReposeTrend, PileAngleGrowsWithSlidingFriction) {
  const ParameterRange range{{"SB", "SB", PairField::kSlidingFriction}, 0.1, 0.6, 3};
  ASSERT_TRUE(ValidateRange(range, "test").ok());
  std::vector<double> mu = RangeValues(range), angle;
  for (double m : mu) {
    StaticReposeConfig c;
    c.dem.time_step = kCoarseStep;
    c.dem.pairs.Set("SB", "SB", MaterialPairValues{0.19, 0.0, 0.1});
    ASSERT_TRUE(SetPairParameter(range.parameter, m, &c.dem.pairs).ok());
    c.floor_material = "SB";
    c.fill_mass = 0.04;  // ~300 spheres of 2.5 mm
    c.cylinder_radius = 0.02;
    c.lift_speed = 0.1;
    c.rest_time = 0.5;
    c.seeds = {1};
    StaticReposeResult r;
    const EngineError e = RunStaticRepose(c, NullObserver(), &r);
    ASSERT_TRUE(e.ok()) << e.message;
    const StaticReposeRun& x = r.runs[0];
    std::printf("mu %.2f: angle %.2f deg, foot %.4f m, %d bins, %lld spheres, %lld lost, %.1f s\n", m, x.angle_deg,
                x.foot_radius, x.fit_points, x.clumps, x.lost, x.wall_time_seconds);
    EXPECT_EQ(x.lost, 0);
    angle.push_back(x.angle_deg);
  }
  EXPECT_EQ(RankCorrelation(mu, angle), 1.0);
  // Measured 0.0, 8.2 and 11.9 deg (mu 0.1, 0.35, 0.6): a slippery pile spreads flat, a rough one
  // stands; demand a third of that rise.
  EXPECT_GT(angle[2] - angle[0], 4.0);
}

TEST(RotatingDrumTrend, AngleGrowsWithRotationSpeed) {
  RotatingDrumConfig c;
  c.dem.time_step = kCoarseStep;
  c.dem.pairs.Set("SB", "SB", MaterialPairValues{0.19, 0.4, 0.1});
  // A rough mantle, so that the bed is carried rather than slipping as a block.
  c.dem.pairs.Set("SB", "SW", MaterialPairValues{0.19, 0.8, 0.1});
  c.radius = 0.04;  // n_c = 149.5 rpm
  c.depth = 0.02;
  c.speeds_rpm = {10.0, 80.0, 130.0};  // Froude number omega^2 R / g = 0.004, 0.29, 0.76
  c.measure_time = 1.0;
  c.seeds = {1};
  RotatingDrumResult r;
  const EngineError e = RunRotatingDrum(c, NullObserver(), &r);
  ASSERT_TRUE(e.ok()) << e.message;
  std::vector<double> angle, centroid;
  for (const RotatingDrumPoint& p : r.points) {
    std::printf("%.0f rpm: angle %.2f +- %.2f deg (%d samples), centroid %.2f deg, %lld spheres, %lld lost, %.1f s\n",
                p.speed_rpm, p.angle_deg, p.angle_std_deg, p.samples, p.centroid_angle_deg, p.clumps, p.lost,
                p.wall_time_seconds);
    EXPECT_EQ(p.lost, 0);
    EXPECT_EQ(p.samples, 20);
    angle.push_back(p.angle_deg);
    centroid.push_back(p.centroid_angle_deg);
  }
  EXPECT_EQ(RankCorrelation(c.speeds_rpm, angle), 1.0);
  EXPECT_EQ(RankCorrelation(c.speeds_rpm, centroid), 1.0);
  // Measured 31.7, 36.2 and 50.1 deg: demand half the rise from the slowest to the fastest.
  EXPECT_GT(angle[2] - angle[0], 9.0);
}

TEST(PlateImpactTrend, FarBoxShareGrowsWithRestitution) {
  const ParameterRange range{{"SB", "SW", PairField::kRestitution}, 0.1, 0.7, 3};
  std::vector<double> cor = RangeValues(range), far;
  for (double e_pw : cor) {
    PlateImpactConfig c;
    c.dem.time_step = kCoarseStep;
    ASSERT_TRUE(SetPairParameter(range.parameter, e_pw, &c.dem.pairs).ok());
    ASSERT_TRUE(SetPairParameter({"SB", "SB", PairField::kRestitution}, e_pw, &c.dem.pairs).ok());
    c.drop_mass = 0.02;  // ~150 spheres
    // Sphere landings spread over a few cm only: boxes cut where a COR moves them.
    c.box_edges = {0.0, 0.08, 0.11, 0.3};
    PlateImpactResult r;
    const EngineError e = RunPlateImpact(c, NullObserver(), &r);
    ASSERT_TRUE(e.ok()) << e.message;
    const PlateImpactRun& x = r.runs[0];
    std::printf("COR %.2f: m1 %.3f m2 %.3f m3 %.3f missed %.3f remaining %.3f, %lld spheres, %.2f s\n", e_pw,
                x.fractions[0], x.fractions[1], x.fractions[2], x.missed_fraction, x.remaining_fraction, x.clumps,
                x.wall_time_seconds);
    // Mass is conserved: every sphere is in a box, missed or still above the rim.
    EXPECT_NEAR(x.fractions[0] + x.fractions[1] + x.fractions[2] + x.missed_fraction + x.remaining_fraction, 1.0,
                1e-12);
    EXPECT_EQ(x.remaining_fraction, 0.0);
    far.push_back(x.fractions[2]);
  }
  EXPECT_EQ(RankCorrelation(cor, far), 1.0);
  // Measured 0.007, 0.059 and 0.124: demand half the rise.
  EXPECT_GT(far[2] - far[0], 0.06);
}

// The calibration's DEM back end runs the experiment it wraps with the table it is given.
TEST(DemCalibrationExperiments, PlateFractionsAreThoseOfTheRunWithTheGivenTable) {
  PlateImpactConfig plate;
  plate.dem.time_step = kCoarseStep;
  plate.drop_mass = 0.02;
  plate.box_edges = {0.0, 0.08, 0.11, 0.3};
  MaterialPairTable table = SeedMaterialPairTable();
  ASSERT_TRUE(SetPairParameter({"SB", "SW", PairField::kRestitution}, 0.7, &table).ok());
  ASSERT_TRUE(SetPairParameter({"SB", "SB", PairField::kRestitution}, 0.7, &table).ok());
  DemCalibrationExperiments ex(StaticReposeConfig{}, RotatingDrumConfig{}, plate, NullObserver());
  std::array<double, 2> m{};
  ASSERT_TRUE(ex.PlateFractions(table, &m).ok());
  plate.dem.pairs = table;
  PlateImpactResult direct;
  ASSERT_TRUE(RunPlateImpact(plate, NullObserver(), &direct).ok());
  EXPECT_EQ(m[0], direct.mean_fractions[0]);  // bit-identical: same scene, seed and threads
  EXPECT_EQ(m[1], direct.mean_fractions[1]);
  // And not the default table's answer (Tab. 1 COR 0.19): the table did reach the run.
  std::array<double, 2> tab1{};
  ASSERT_TRUE(ex.PlateFractions(SeedMaterialPairTable(), &tab1).ok());
  EXPECT_NE(tab1[1], m[1]);
}

}  // namespace
}  // namespace sorter::engine::dem

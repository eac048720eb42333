// Recovery of Tab. 1 by the calibration's first stage (seed Appendix A.1), on the DEM
// static-repose experiment with the sand-lime brick clumps: a twin experiment. The
// "measurement" is the pile angle the Tab. 1 parameters give (seeds 11-13, standing in for
// a lab's repeats); the calibration starts from Appendix A's initial values and is given
// that angle with its spread as the target; it runs its own seeds (1, 2), so target and
// fit do not share noise. Not a test (tens of minutes); run by hand:
//   dem_calibration_recovery friction   stage 1 with sliding friction free, rolling at Tab. 1
//   dem_calibration_recovery both       stage 1 as the seed sets it up, both frictions free
//   dem_calibration_recovery sweep      the angle over sliding friction (seeds 1, 2): where it responds
// It prints every evaluation, the fitted values against Tab. 1, and the parameter spread
// the angle's spread allows (spread / |d angle / d mu|, the slope from a central
// difference at the fitted point).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "engine/dem/calibration/calibration_run.h"
#include "engine/dem/calibration/static_repose.h"
#include "engine/dem/transport/builtin_clump_libraries.h"

namespace sorter::engine::dem {
namespace {

StaticReposeConfig Pile(std::vector<uint64_t> seeds) {
  StaticReposeConfig c;
  if (const std::string e = LoadBuiltinClumpLibrary("sand_lime_brick", &c.particles.library); !e.empty())
    std::fprintf(stderr, "%s\n", e.c_str());
  c.particles.pair_code = "SB";
  c.dem.time_step = 2.5e-5;  // t_c / 20, the engine's coarsest legal step
  c.seeds = std::move(seeds);
  return c;
}

// Only the static angle is measured: stage 1 alone. The drum and plate stages have no
// parameters here, and the driver's verification rerun of the drum gets the targets back.
class StaticOnly : public CalibrationExperiments {
 public:
  StaticOnly(StaticReposeConfig pile, std::vector<double> drum_targets)
      : pile_(std::move(pile)), drum_targets_(std::move(drum_targets)) {}
  EngineError StaticAngle(const MaterialPairTable& pairs, double* angle_deg) override {
    pile_.dem.pairs = pairs;
    StaticReposeResult r;
    if (EngineError e = RunStaticRepose(pile_, NullObserver(), &r); !e.ok()) return e;
    *angle_deg = r.mean_angle_deg;
    MaterialPairValues v;
    (void)pairs.Lookup("SB", "SB", &v);
    std::printf("  evaluation %d: mu %.4f mu_r %.5f -> %.2f deg (seeds", ++calls_, v.sliding_friction,
                v.rolling_friction, *angle_deg);
    for (const StaticReposeRun& x : r.runs) std::printf(" %.2f", x.angle_deg);
    std::printf(", %.0f s)\n", Wall(r));
    std::fflush(stdout);
    return EngineError::Ok();
  }
  EngineError DrumAngles(const MaterialPairTable&, std::vector<double>* angles) override {
    *angles = drum_targets_;
    return EngineError::Ok();
  }
  EngineError PlateFractions(const MaterialPairTable&, std::array<double, 2>* f) override {
    *f = {0.0, 0.0};
    return EngineError::Ok();
  }

 private:
  static double Wall(const StaticReposeResult& r) {
    double w = 0.0;
    for (const StaticReposeRun& x : r.runs) w += x.wall_time_seconds;
    return w;
  }
  StaticReposeConfig pile_;
  std::vector<double> drum_targets_;
  int calls_ = 0;
};

int Sweep() {
  for (double mu : {0.05, 0.1, 0.19, 0.3, 0.5}) {
    StaticReposeConfig c = Pile({1, 2});
    c.dem.pairs = SeedMaterialPairTable();
    MaterialPairValues v;
    (void)c.dem.pairs.Lookup("SB", "SB", &v);
    v.sliding_friction = mu;
    c.dem.pairs.Set("SB", "SB", v);
    StaticReposeResult r;
    if (EngineError e = RunStaticRepose(c, NullObserver(), &r); !e.ok()) {
      std::printf("error: %s\n", e.message.c_str());
      return 1;
    }
    std::printf("mu %.2f: %.2f +- %.2f deg (seeds", mu, r.mean_angle_deg, r.std_angle_deg);
    for (const StaticReposeRun& x : r.runs) std::printf(" %.2f", x.angle_deg);
    std::printf(")\n");
    std::fflush(stdout);
  }
  return 0;
}

int Recover(bool both) {
  const MaterialPairTable tab1 = SeedMaterialPairTable();
  MaterialPairValues truth;
  (void)tab1.Lookup("SB", "SB", &truth);

  StaticReposeConfig measure = Pile({11, 12, 13});
  measure.dem.pairs = tab1;
  StaticReposeResult m;
  if (EngineError e = RunStaticRepose(measure, NullObserver(), &m); !e.ok()) {
    std::printf("error: %s\n", e.message.c_str());
    return 1;
  }
  std::printf("target (Tab. 1, seeds 11-13): %.2f +- %.2f deg\n", m.mean_angle_deg, m.std_angle_deg);

  CalibrationConfig c = SeedCalibrationConfig("SB", "SW");
  c.start = tab1;
  // Appendix A's initial values in the entries stage 1 fits.
  MaterialPairValues start = truth;
  start.sliding_friction = 0.5;
  if (both) start.rolling_friction = 0.01;
  c.start.Set("SB", "SB", start);
  if (!both) c.static_repose.pop_back();  // rolling friction stays at Tab. 1
  c.drum.clear();
  c.plate.clear();
  c.targets.static_angle_deg = m.mean_angle_deg;
  c.uncertainties.static_angle_deg = std::max(m.std_angle_deg, 0.5);
  c.targets.drum_angles_deg = {30.0, 30.0, 30.0};
  c.uncertainties.drum_angles_deg = {1.0, 1.0, 1.0};
  c.uncertainties.plate_fractions = {1.0, 1.0};
  c.search.max_evaluations = both ? 24 : 14;
  // Above mu ~ 0.5 the clumps' angle stops rising and seed noise (+-4 deg) dominates: a
  // simplex from Appendix A's 0.5 walks off toward mu = 1 (measured: 23.7, 20.4, 18.1,
  // 19.0 deg at 0.5, 0.74, 0.98, 1.0). The coarse start grid finds the responsive part.
  c.search.start_grid = both ? 3 : 5;
  c.search.extent_tolerance = 0.01;
  c.search.value_tolerance = 0.05;
  c.sensitivity = true;

  StaticOnly ex(Pile({1, 2}), c.targets.drum_angles_deg);
  CalibrationResult r;
  if (EngineError e = RunCalibration(c, ex, 3, &r); !e.ok()) {
    std::printf("error: %s\n", e.message.c_str());
    return 1;
  }
  MaterialPairValues fit;
  (void)r.fitted.Lookup("SB", "SB", &fit);
  const CalibrationStageResult& s = r.stages[0];
  std::printf("stage 1: %d evaluations, misfit %.3f, converged %s\n", s.evaluations, s.misfit,
              s.converged ? "yes" : "no");
  std::printf("fitted: mu %.4f (Tab. 1 %.4f), mu_r %.5f (Tab. 1 %.5f); verification angle %.2f deg\n",
              fit.sliding_friction, truth.sliding_friction, fit.rolling_friction, truth.rolling_friction,
              r.verification.static_angle_deg);
  for (const SensitivityRow& row : r.sensitivity) {
    if (row.quantity != "static_angle_deg") continue;
    const double spread = std::abs(row.derivative) > 0.0 ? m.std_angle_deg / std::abs(row.derivative) : INFINITY;
    const double value = row.parameter.field == PairField::kSlidingFriction ? fit.sliding_friction
                                                                             : fit.rolling_friction;
    const double tab = row.parameter.field == PairField::kSlidingFriction ? truth.sliding_friction
                                                                           : truth.rolling_friction;
    std::printf("d angle / d %s = %.2f deg per unit; the angle's spread allows +- %.4f; |fit - Tab. 1| = %.4f: %s\n",
                PairFieldName(row.parameter.field), row.derivative, spread, std::abs(value - tab),
                std::abs(value - tab) <= spread ? "recovered within the spread" : "NOT within the spread");
  }
  return 0;
}

}  // namespace
}  // namespace sorter::engine::dem

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "";
  if (what == "friction") return sorter::engine::dem::Recover(false);
  if (what == "both") return sorter::engine::dem::Recover(true);
  if (what == "sweep") return sorter::engine::dem::Sweep();
  std::fprintf(stderr, "usage: %s friction|both|sweep\n", argv[0]);
  return 2;
}

#include "scenario/calibration_validation.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <utility>
#include <vector>

#include "engine/dem/calibration/calibration_run.h"
#include "engine/dem/calibration/rotating_drum.h"
#include "scenario/dem_settings_validation.h"
#include "scenario/transport_validation.h"

namespace sorter::scenario {
namespace {

// Physical lower bounds of the experiments' speeds (each also bounds the run's length).
constexpr double kMinLiftSpeed = 1e-3;  // m/s, static_repose.setup.lift_speed
// A drum of R = 5 cm at 0.5 rpm is deep in the slumping regime (Froude number 1.4e-5);
// slower changes no measurable angle and a quarter turn of spin-up would take 30 s or more.
constexpr double kMinDrumRpm = 0.5;
// Spin-up (spin_up_revolutions at the slowest speed) longer than this is refused.
constexpr double kMaxSpinUpSeconds = 300;

namespace dem = engine::dem;

// The engine's structs are the single source of defaults.
const dem::StaticReposeConfig& StaticDefaults() {
  static const dem::StaticReposeConfig d;
  return d;
}
const dem::RotatingDrumConfig& DrumDefaults() {
  static const dem::RotatingDrumConfig d;
  return d;
}
const dem::PlateImpactConfig& PlateDefaults() {
  static const dem::PlateImpactConfig d;
  return d;
}

double DefaultTimeStep() {  // s, the engine's default
  static const double v = engine::dem::DemSettings{}.time_step;
  return v;
}

// The given value when present and in range (a bad one is reported by its own check),
// else the default: what dependent checks compare against.
double Effective(bool has, double value, const Interval& range, double fallback) {
  return has && range.Contains(value) ? value : fallback;
}

double Gravity(const v1::Scenario& s) {
  return Effective(s.has_gravity(), s.gravity(), OC(0, 100), engine::dem::RotatingDrumConfig{}.gravity);
}

double TimeStep(const v1::DemSettings& d) {
  return Effective(d.has_time_step(), d.time_step(), CC(1e-8, 1e-3), DefaultTimeStep());
}

bool IsBuiltinLibrary(const std::string& name) {
  const std::vector<std::string>& names = BuiltinClumpLibraryNamesForValidation();
  return std::find(names.begin(), names.end(), name) != names.end();
}

// calibration.proto: "B" for brick, "SB" for sand_lime_brick and for spheres.
std::string EffectivePairCode(const v1::CalibrationMaterial& m) {
  if (!m.pair_code().empty()) return m.pair_code();
  return m.clump_library() == "brick" ? "B" : "SB";
}

// Returns the material's pair code, or "" when it is unusable (reported).
std::string CheckMaterial(Checker& c, const std::string& p, const v1::CalibrationMaterial& m) {
  bool ok = true;
  const bool spheres = m.clump_library().empty();
  if (!spheres && !IsBuiltinLibrary(m.clump_library())) {
    std::string allowed;
    for (const std::string& n : BuiltinClumpLibraryNamesForValidation()) allowed += (allowed.empty() ? "" : ", ") + n;
    c.Fail(Field(p, "clump_library"), "unknown library \"" + m.clump_library().substr(0, 80) + "\"; built-in: " +
                                          allowed + " (empty = single spheres)");
    ok = false;
  }
  if (!m.pair_code().empty() && !IsMaterialName(m.pair_code())) {
    c.Fail(Field(p, "pair_code"), "must match [A-Za-z0-9_-]{1,64}, got \"" + m.pair_code().substr(0, 80) + "\"");
    ok = false;
  }
  // A value that does nothing is refused rather than silently ignored.
  const char* not_spheres = "only for single spheres (clump_library empty)";
  if (m.has_sphere_radius()) {
    if (!spheres) c.Fail(Field(p, "sphere_radius"), not_spheres);
    else c.Real(Field(p, "sphere_radius"), m.sphere_radius(), CC(5e-4, 0.02), "m");
  }
  if (m.has_sphere_density()) {
    if (!spheres) c.Fail(Field(p, "sphere_density"), not_spheres);
    else c.Real(Field(p, "sphere_density"), m.sphere_density(), OC(0, 1e5), "kg/m^3");
  }
  if (m.has_library_density()) {
    if (spheres) c.Fail(Field(p, "library_density"), "only with a clump_library");
    else c.Real(Field(p, "library_density"), m.library_density(), OC(0, 1e5), "kg/m^3");
  }
  return ok ? EffectivePairCode(m) : "";
}

// A wall's pair code; "" = the default.
void CheckCode(Checker& c, const std::string& path, const std::string& code) {
  if (!code.empty() && !IsMaterialName(code)) {
    c.Fail(path, "must match [A-Za-z0-9_-]{1,64}, got \"" + code.substr(0, 80) + "\"");
  }
}

std::string CodeOr(const std::string& code, const std::string& fallback) { return code.empty() ? fallback : code; }

// The effective pair table: dem.pairs over the seed's Tab. 1 (values do not matter here).
engine::MaterialPairTable PairTable(const v1::DemSettings& d) {
  engine::MaterialPairTable table = engine::SeedMaterialPairTable();
  for (const v1::MaterialPair& pair : d.pairs()) table.Set(pair.a(), pair.b(), {});
  return table;
}

// Every (particle, partner) contact the experiment has must be in the pair table.
void CheckPairs(Checker& c, const std::string& run_path, const std::string& particle, const v1::DemSettings& d,
                const std::vector<std::pair<std::string, std::string>>& partners) {
  if (particle.empty()) return;
  const engine::MaterialPairTable table = PairTable(d);
  std::set<std::string> reported;
  for (const auto& [code, what] : partners) {
    engine::MaterialPairValues v;
    if (table.Lookup(particle, code, &v).ok() || !reported.insert(code).second) continue;
    c.Fail(Field(run_path, "dem.pairs"), "a material pair is missing from the table: (" + particle + ", " + code +
                                             ") for the material against " + what +
                                             "; add it to dem.pairs (seed Tab. 1 has SB and B against SB, B, CB, SW)");
  }
}

void CheckSeeds(Checker& c, const std::string& p, int size) { c.MaxSize(p, size, kMaxCalibrationSeeds, "seeds"); }

// Setup checks; each returns the wall codes its experiment touches.
std::vector<std::pair<std::string, std::string>> CheckStaticSetup(Checker& c, const std::string& p,
                                                                   const v1::StaticReposeSetup& s) {
  const auto& d = StaticDefaults();
  CheckCode(c, Field(p, "floor_material"), s.floor_material());
  CheckCode(c, Field(p, "cylinder_material"), s.cylinder_material());
  if (s.has_cylinder_radius()) c.Real(Field(p, "cylinder_radius"), s.cylinder_radius(), OC(0, 1), "m");
  const double radius = Effective(s.has_cylinder_radius(), s.cylinder_radius(), OC(0, 1), d.cylinder_radius);
  if (s.has_cylinder_sphere_radius() || s.has_cylinder_radius()) {
    Interval iv = CC(2e-4, radius / 2);
    const double v = s.has_cylinder_sphere_radius() ? s.cylinder_sphere_radius() : d.cylinder_sphere_radius;
    c.Real(Field(p, "cylinder_sphere_radius"), v, iv, "m (up to cylinder_radius / 2)");
  }
  if (s.has_fill_mass()) c.Real(Field(p, "fill_mass"), s.fill_mass(), OC(0, 100), "kg");
  if (s.has_settle_time()) c.Real(Field(p, "settle_time"), s.settle_time(), CC(0, 100), "s");
  // At least 1 mm/s: the seed lifts "slowly" (5 cm/s by default); a pile is quasi-static
  // well above 1 mm/s already, and slower only costs time (a 10 cm lift takes 100 s).
  if (s.has_lift_speed()) c.Real(Field(p, "lift_speed"), s.lift_speed(), CC(kMinLiftSpeed, 1), "m/s");
  if (s.has_rest_time()) c.Real(Field(p, "rest_time"), s.rest_time(), OC(0, 100), "s");
  if (s.has_floor_half_size() || s.has_cylinder_radius()) {
    Interval iv = OC(2 * radius, 10);
    iv.lo_name = "2 cylinder_radius";
    const double v = s.has_floor_half_size() ? s.floor_half_size() : d.floor_half_size;
    c.Real(Field(p, "floor_half_size"), v, iv, "m");
  }
  if (s.has_profile_bin_diameters()) {
    c.Real(Field(p, "profile_bin_diameters"), s.profile_bin_diameters(), OC(0, 4), "particle diameters");
  }
  if (s.has_foot_height_diameters()) {
    c.Real(Field(p, "foot_height_diameters"), s.foot_height_diameters(), OC(0, 100), "particle diameters");
  }
  if (s.has_fit_inner_fraction()) c.Real(Field(p, "fit_inner_fraction"), s.fit_inner_fraction(), CO(0, 1), "");
  CheckSeeds(c, Field(p, "seeds"), s.seeds_size());
  return {{CodeOr(s.floor_material(), d.floor_material), "the floor"},
          {CodeOr(s.cylinder_material(), d.cylinder_material), "the cylinder"}};
}

// *speeds: the effective number of drum speeds.
std::vector<std::pair<std::string, std::string>> CheckDrumSetup(Checker& c, const std::string& p,
                                                                 const v1::RotatingDrumSetup& s, double gravity,
                                                                 double time_step, size_t* speeds) {
  const auto& d = DrumDefaults();
  CheckCode(c, Field(p, "wall_material"), s.wall_material());
  if (s.has_radius()) c.Real(Field(p, "radius"), s.radius(), OC(0, 1), "m");
  if (s.has_depth()) c.Real(Field(p, "depth"), s.depth(), OC(0, 1), "m");
  if (s.has_wall_segments()) c.Int(Field(p, "wall_segments"), s.wall_segments(), 12, 720);
  if (s.has_fill_fraction()) c.Real(Field(p, "fill_fraction"), s.fill_fraction(), OO(0, 1), "of the drum volume");
  if (s.has_packing_fraction()) c.Real(Field(p, "packing_fraction"), s.packing_fraction(), OC(0, 0.74), "");
  const double radius = Effective(s.has_radius(), s.radius(), OC(0, 1), d.radius);
  const double critical = dem::CriticalDrumSpeedRpm(radius, gravity);
  const std::string sp = Field(p, "speeds_rpm");
  if (c.MaxSize(sp, s.speeds_rpm_size(), kMaxDrumSpeeds, "speeds")) {
    for (int i = 0; i < s.speeds_rpm_size(); ++i) {
      const double rpm = s.speeds_rpm(i);
      if (!(rpm >= kMinDrumRpm)) {
        c.Real(Index(sp, i), rpm, CO(kMinDrumRpm, critical), "rpm");
      } else if (!(rpm < critical)) {
        const std::string nc = Num(std::round(critical * 100) / 100);  // to 0.01 rpm, no rounding noise
        c.Fail(Index(sp, i), "must be in [" + Num(kMinDrumRpm) + ", n_c) rpm, got " + Num(rpm) +
                                 " rpm: at or past centrifuging; the critical speed n_c = 60/(2 pi) sqrt(g/R) is " +
                                 nc + " rpm for R = " + Num(radius) + " m and g = " + Num(gravity) + " m/s^2");
      }
    }
  }
  *speeds = s.speeds_rpm_size() > 0 ? static_cast<size_t>(s.speeds_rpm_size()) : d.speeds_rpm.size();
  if (s.has_settle_time()) c.Real(Field(p, "settle_time"), s.settle_time(), CC(0, 100), "s");
  if (s.has_spin_up_revolutions() &&
      c.Real(Field(p, "spin_up_revolutions"), s.spin_up_revolutions(), CC(0, 100), "turns")) {
    // The spin-up at the slowest speed is simulated time too: bounded.
    double slowest = 0;
    for (double rpm : s.speeds_rpm()) slowest = slowest == 0 ? rpm : std::min(slowest, rpm);
    if (s.speeds_rpm_size() == 0) slowest = *std::min_element(d.speeds_rpm.begin(), d.speeds_rpm.end());
    const double spin_up = s.spin_up_revolutions() * 60.0 / slowest;
    if (slowest >= kMinDrumRpm && !(spin_up <= kMaxSpinUpSeconds)) {
      c.Fail(Field(p, "spin_up_revolutions"), "at most " + Num(kMaxSpinUpSeconds) +
                                                  " s of spin-up at the slowest speed (" + Num(slowest) + " rpm), got " +
                                                  Num(spin_up) + " s");
    }
  }
  if (s.has_measure_time()) c.Real(Field(p, "measure_time"), s.measure_time(), OC(0, 100), "s");
  const double measure = Effective(s.has_measure_time(), s.measure_time(), OC(0, 100), d.measure_time);
  if (s.has_sample_interval() || s.has_measure_time()) {
    Interval iv = CC(time_step, measure);
    iv.lo_name = "dem.time_step";
    const double v = s.has_sample_interval() ? s.sample_interval() : d.sample_interval;
    c.Real(Field(p, "sample_interval"), v, iv, "s (up to measure_time)");
  }
  if (s.has_profile_half_width()) c.Real(Field(p, "profile_half_width"), s.profile_half_width(), OO(0, 1), "of R");
  if (s.has_end_cap_sliding_friction()) {
    c.Real(Field(p, "end_cap_sliding_friction"), s.end_cap_sliding_friction(), CC(0, 10), "");
  }
  CheckSeeds(c, Field(p, "seeds"), s.seeds_size());
  return {{CodeOr(s.wall_material(), d.wall_material), "the drum's mantle"}};
}

std::vector<std::pair<std::string, std::string>> CheckPlateSetup(Checker& c, const std::string& p,
                                                                  const v1::PlateImpactSetup& s) {
  const auto& d = PlateDefaults();
  CheckCode(c, Field(p, "plate_material"), s.plate_material());
  if (s.has_plate_angle_deg()) c.Real(Field(p, "plate_angle_deg"), s.plate_angle_deg(), OO(0, 90), "deg");
  if (s.has_plate_length()) c.Real(Field(p, "plate_length"), s.plate_length(), OC(0, 10), "m");
  if (s.has_plate_width()) c.Real(Field(p, "plate_width"), s.plate_width(), OC(0, 10), "m");
  if (s.has_drop_mass()) c.Real(Field(p, "drop_mass"), s.drop_mass(), OC(0, 10), "kg");
  if (s.has_drop_height()) c.Real(Field(p, "drop_height"), s.drop_height(), OC(0, 10), "m");
  const double width = Effective(s.has_plate_width(), s.plate_width(), OC(0, 10), d.plate_width);
  if (s.has_block_width() || s.has_plate_width()) {
    const double v = s.has_block_width() ? s.block_width() : d.block_width;
    c.Real(Field(p, "block_width"), v, OO(0, width), "m (below plate_width)");
  }
  const std::string ep = Field(p, "box_edges");
  if (s.box_edges_size() != 0 && s.box_edges_size() != 4) {
    c.Fail(ep, "exactly 4 edges e0 < e1 < e2 < e3 (m) when given, got " + std::to_string(s.box_edges_size()));
  } else {
    for (int k = 0; k + 1 < s.box_edges_size(); ++k) {
      if (!std::isfinite(s.box_edges(k)) || !(s.box_edges(k) < s.box_edges(k + 1))) {
        c.Fail(Index(ep, k + 1), "edges must be finite and increase: must be greater than box_edges[" +
                                     std::to_string(k) + "] (" + Num(s.box_edges(k)) + "), got " +
                                     Num(s.box_edges(k + 1)));
        break;
      }
    }
  }
  const double angle = Effective(s.has_plate_angle_deg(), s.plate_angle_deg(), OO(0, 90), d.plate_angle_deg);
  const double length = Effective(s.has_plate_length(), s.plate_length(), OC(0, 10), d.plate_length);
  const double lower_edge_z = -0.5 * length * std::sin(angle * std::numbers::pi / 180.0);
  if (s.has_box_rim_z() || s.has_plate_angle_deg() || s.has_plate_length()) {
    const double v = s.has_box_rim_z() ? s.box_rim_z() : d.box_rim_z;
    Interval iv = CO(-10, lower_edge_z);
    c.Real(Field(p, "box_rim_z"), v, iv, "m (below the plate's lower edge)");
  }
  if (s.has_max_time()) c.Real(Field(p, "max_time"), s.max_time(), OC(0, 100), "s");
  CheckSeeds(c, Field(p, "seeds"), s.seeds_size());
  return {{CodeOr(s.plate_material(), d.plate_material), "the plate"}};
}

// The material, the DEM settings and the pairs of one experiment.
template <class Run>
std::string CheckMaterialAndDem(Checker& c, const std::string& p, const Run& run) {
  const std::string code = CheckMaterial(c, Field(p, "material"), run.material());
  if (run.has_dem()) CheckDemSettings(c, Field(p, "dem"), run.dem());
  return code;
}

std::vector<std::pair<std::string, std::string>> WithItself(const std::string& code,
                                                            std::vector<std::pair<std::string, std::string>> walls) {
  walls.insert(walls.begin(), {code, "itself"});
  return walls;
}

void CheckMeasurement(Checker& c, const std::string& p, const v1::CalibrationMeasurement& m, bool present,
                      const Interval& value_range, const char* unit) {
  if (!present) {
    c.Fail(p, "required: the measured value and its uncertainty");
    return;
  }
  c.Real(Field(p, "value"), m.value(), value_range, unit);
  c.Real(Field(p, "uncertainty"), m.uncertainty(), OC(0, 1e6), "(one standard deviation, > 0)");
}

void CheckTargets(Checker& c, const std::string& p, const v1::CalibrationRun& run, size_t drum_speeds) {
  if (!run.has_targets()) {
    c.Fail(p, "required: the measured static angle, drum angles (one per speed) and plate fractions m1, m2");
    return;
  }
  const v1::CalibrationTargets& t = run.targets();
  CheckMeasurement(c, Field(p, "static_angle_deg"), t.static_angle_deg(), t.has_static_angle_deg(), CC(0, 90), "deg");
  const std::string dp = Field(p, "drum_angles_deg");
  if (static_cast<size_t>(t.drum_angles_deg_size()) != drum_speeds) {
    c.Fail(dp, "one target per drum speed: rotating_drum.speeds_rpm has " + std::to_string(drum_speeds) +
                   " speeds, got " + std::to_string(t.drum_angles_deg_size()) + " targets");
  } else {
    for (int i = 0; i < t.drum_angles_deg_size(); ++i) {
      CheckMeasurement(c, Index(dp, i), t.drum_angles_deg(i), true, CC(0, 90), "deg");
    }
  }
  CheckMeasurement(c, Field(p, "plate_m1"), t.plate_m1(), t.has_plate_m1(), CC(0, 1), "(mass fraction)");
  CheckMeasurement(c, Field(p, "plate_m2"), t.plate_m2(), t.has_plate_m2(), CC(0, 1), "(mass fraction)");
}

void CheckFits(Checker& c, const std::string& p, const google::protobuf::RepeatedPtrField<v1::ParameterFit>& fits,
               const engine::MaterialPairTable& table) {
  if (!c.MaxSize(p, fits.size(), kMaxFitsPerStage, "parameters")) return;
  for (int i = 0; i < fits.size(); ++i) {
    const v1::ParameterFit& f = fits[i];
    const std::string path = Index(p, i);
    bool names_ok = true;
    for (const auto& [name, value] : {std::pair<const char*, const std::string&>{"a", f.a()}, {"b", f.b()}}) {
      if (!IsMaterialName(value)) {
        c.Fail(Field(path, name), "must match [A-Za-z0-9_-]{1,64}, got \"" + value.substr(0, 80) + "\"");
        names_ok = false;
      }
    }
    engine::MaterialPairValues unused;
    if (names_ok && !table.Lookup(f.a(), f.b(), &unused).ok()) {
      c.Fail(path, "the pair (" + f.a() + ", " + f.b() + ") is not in the pair table; add it to dem.pairs");
    }
    c.Enum(Field(path, "field"), f.field(), v1::PairField_descriptor(), true);
    // The field's physical range (engine/dem/calibration/parameter_range.h).
    const Interval physical = f.field() == v1::PAIR_FIELD_RESTITUTION ? OC(0, 1) : CC(0, 10);
    const bool lo_ok = c.Real(Field(path, "lo"), f.lo(), physical, "");
    const bool hi_ok = c.Real(Field(path, "hi"), f.hi(), physical, "");
    if (!lo_ok || !hi_ok) continue;
    if (!(f.hi() > f.lo())) {
      c.Fail(Field(path, "hi"), "the range is empty: must be greater than lo (" + Num(f.lo()) + "), got " + Num(f.hi()));
      continue;
    }
    Interval range = CC(f.lo(), f.hi());
    c.Real(Field(path, "initial"), f.initial(), range, "(within [lo, hi])");
  }
}

void CheckSearch(Checker& c, const std::string& p, const v1::NelderMeadSearch& s, int max_fits) {
  if (s.has_max_evaluations()) {
    const int64_t lo = std::max<int64_t>(3, max_fits + 1);
    c.Int(Field(p, "max_evaluations"), s.max_evaluations(), lo, 1000, lo > 3 ? "parameters + 1" : "");
  }
  if (s.has_initial_step()) c.Real(Field(p, "initial_step"), s.initial_step(), OC(0, 1), "of each range");
  if (s.has_value_tolerance()) c.Real(Field(p, "value_tolerance"), s.value_tolerance(), CC(0, 1e3), "");
  if (s.has_extent_tolerance()) c.Real(Field(p, "extent_tolerance"), s.extent_tolerance(), CC(0, 1), "of the ranges");
  if (s.has_start_grid() && s.start_grid() != 0) {
    if (c.Int(Field(p, "start_grid"), s.start_grid(), 2, 11)) {  // 0 = off, skipped above
      // The grid counts against the budget: start_grid^n points before the simplex.
      const int64_t budget = s.has_max_evaluations() ? s.max_evaluations() : engine::dem::NelderMeadOptions{}.max_evaluations;
      const double grid = std::pow(static_cast<double>(s.start_grid()), max_fits);
      if (grid + max_fits + 1 > static_cast<double>(budget)) {
        c.Fail(Field(p, "start_grid"), Num(s.start_grid()) + " points per parameter make " + Num(grid) +
                                          " grid points for " + Num(max_fits) + " parameters; max_evaluations (" +
                                          Num(static_cast<double>(budget)) + ") must be at least grid + parameters + 1");
      }
    }
  }
}

}  // namespace

bool IsCalibrationKind(const v1::Scenario& s) {
  switch (s.run_case()) {
    case v1::Scenario::kStaticRepose:
    case v1::Scenario::kRotatingDrum:
    case v1::Scenario::kPlateImpact:
    case v1::Scenario::kCalibration: return true;
    default: return false;
  }
}

void CheckStaticReposeRun(Checker& c, const std::string& p, const v1::StaticReposeRun& run, const v1::Scenario&) {
  const std::string code = CheckMaterialAndDem(c, p, run);
  CheckPairs(c, p, code, run.dem(), WithItself(code, CheckStaticSetup(c, Field(p, "setup"), run.setup())));
}

void CheckRotatingDrumRun(Checker& c, const std::string& p, const v1::RotatingDrumRun& run, const v1::Scenario& s) {
  const std::string code = CheckMaterialAndDem(c, p, run);
  size_t speeds = 0;
  CheckPairs(c, p, code, run.dem(),
             WithItself(code, CheckDrumSetup(c, Field(p, "setup"), run.setup(), Gravity(s), TimeStep(run.dem()), &speeds)));
}

void CheckPlateImpactRun(Checker& c, const std::string& p, const v1::PlateImpactRun& run, const v1::Scenario&) {
  const std::string code = CheckMaterialAndDem(c, p, run);
  CheckPairs(c, p, code, run.dem(), WithItself(code, CheckPlateSetup(c, Field(p, "setup"), run.setup())));
}

void CheckCalibrationRun(Checker& c, const std::string& p, const v1::CalibrationRun& run, const v1::Scenario& s) {
  const std::string code = CheckMaterialAndDem(c, p, run);
  auto walls = CheckStaticSetup(c, Field(p, "static_repose"), run.static_repose());
  size_t speeds = 0;
  for (auto& w : CheckDrumSetup(c, Field(p, "rotating_drum"), run.rotating_drum(), Gravity(s), TimeStep(run.dem()),
                                &speeds)) {
    walls.push_back(w);
  }
  for (auto& w : CheckPlateSetup(c, Field(p, "plate_impact"), run.plate_impact())) walls.push_back(w);
  CheckPairs(c, p, code, run.dem(), WithItself(code, walls));

  CheckTargets(c, Field(p, "targets"), run, speeds);
  const engine::MaterialPairTable table = PairTable(run.dem());
  CheckFits(c, Field(p, "static_repose_fit"), run.static_repose_fit(), table);
  CheckFits(c, Field(p, "rotating_drum_fit"), run.rotating_drum_fit(), table);
  CheckFits(c, Field(p, "plate_impact_fit"), run.plate_impact_fit(), table);
  // Empty lists = the seed's stages, on pairs CheckPairs required above.
  const bool seed_stages =
      run.static_repose_fit().empty() && run.rotating_drum_fit().empty() && run.plate_impact_fit().empty();
  const int max_fits = std::max({run.static_repose_fit_size(), run.rotating_drum_fit_size(),
                                 run.plate_impact_fit_size(), seed_stages ? 2 : 0});
  if (run.has_search()) CheckSearch(c, Field(p, "search"), run.search(), max_fits);
}

}  // namespace sorter::scenario

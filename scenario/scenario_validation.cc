#include "scenario/scenario_validation.h"

#include "engine/adjust/sorter_geometry_2d.h"
#include "engine/adjust/genetic_algorithm.h"
#include "scenario/calibration_validation.h"
#include "scenario/run_kinds.h"
#include "scenario/convergence_validation.h"
#include "scenario/lift_validation.h"
#include "scenario/scene_validation.h"
#include "scenario/sorting_validation.h"
#include "scenario/sweep_validation.h"
#include "scenario/transport_validation.h"
#include "scenario/validation_checker.h"

#include <google/protobuf/descriptor.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

namespace sorter::scenario {
namespace {

namespace pb = google::protobuf;

// Defaults that other fields' ranges depend on (scenario.proto).
// The engine's default GeneticAlgorithm.min_generations.
uint32_t DefaultMinGenerations() {  // the engine's GeneticAlgorithm.min_generations
  static const uint32_t v = static_cast<uint32_t>(engine::GaConfig{}.min_generations);
  return v;
}

constexpr int kMaxRepresentatives = 100;
constexpr int kMaxVelocityPoints = 100;
constexpr int kMaxStudySteps = 20;
constexpr size_t kMaxLabelChars = 200;
constexpr size_t kMaxScenarioNameChars = 200;
constexpr size_t kMaxDescriptionChars = 4000;
constexpr size_t kMaxRequestIdChars = 128;

void CheckSorter(Checker& c, const std::string& p, const v1::Sorter& s) {
  if (s.has_belt()) {
    const std::string b = Field(p, "belt");
    const v1::Belt& belt = s.belt();
    if (belt.has_length()) c.Real(Field(b, "length"), belt.length(), OC(0, 10), "m");
    if (belt.has_width()) c.Real(Field(b, "width"), belt.width(), OC(0, 5), "m");
  }
  if (s.has_nozzle_bar()) {
    const std::string n = Field(p, "nozzle_bar");
    const v1::NozzleBar& bar = s.nozzle_bar();
    if (bar.has_nozzle_count()) c.Int(Field(n, "nozzle_count"), bar.nozzle_count(), 1, 1024);
    if (bar.has_pitch()) c.Real(Field(n, "pitch"), bar.pitch(), OC(0, 0.1), "m");
    if (bar.has_outlet_diameter()) c.Real(Field(n, "outlet_diameter"), bar.outlet_diameter(), OC(0, 0.02), "m");
    if (bar.has_outlet_spacing()) c.Real(Field(n, "outlet_spacing"), bar.outlet_spacing(), CC(0, 0.05), "m");
    if (bar.has_x()) c.Real(Field(n, "x"), bar.x(), CC(-0.5, 1), "m");
    if (bar.has_z()) c.Real(Field(n, "z"), bar.z(), CC(-1, 1), "m");
    if (bar.has_jet_angle_deg()) c.Real(Field(n, "jet_angle_deg"), bar.jet_angle_deg(), CC(-90, 90), "deg");
  }
  if (s.has_reject_container()) {
    const std::string r = Field(p, "reject_container");
    const v1::RejectContainer& rc = s.reject_container();
    if (rc.has_x()) c.Real(Field(r, "x"), rc.x(), CC(-0.5, 2), "m");
    if (rc.has_z()) c.Real(Field(r, "z"), rc.z(), CC(-2, 1), "m");
    if (rc.has_opening_angle_deg()) {
      c.Real(Field(r, "opening_angle_deg"), rc.opening_angle_deg(), OO(0, 180), "deg");
    }
    if (rc.has_opening_length()) c.Real(Field(r, "opening_length"), rc.opening_length(), OC(0, 1), "m");
    if (rc.has_depth()) c.Real(Field(r, "depth"), rc.depth(), OC(0, 2), "m");
  }
  if (s.has_accept_container()) {
    const std::string a = Field(p, "accept_container");
    const v1::AcceptContainer& ac = s.accept_container();
    if (ac.has_z()) c.Real(Field(a, "z"), ac.z(), CC(-3, 0), "m");
    if (ac.has_opening_width()) c.Real(Field(a, "opening_width"), ac.opening_width(), OC(0, 2), "m");
    if (ac.has_depth()) c.Real(Field(a, "depth"), ac.depth(), OC(0, 2), "m");
  }
}

void CheckJet(Checker& c, const std::string& p, const v1::JetField& jet, const v1::Scenario& s) {
  if (!jet.grid_asset().empty()) {
    if (s.run_case() != v1::Scenario::kSortingRun && s.run_case() != v1::Scenario::kSweep) {
      c.Fail(Field(p, "grid_asset"), "only sorting runs (and sweeps of them) use a grid field");
    } else if (!jet.grid_file().empty()) {
      c.Fail(Field(p, "grid_asset"), "give grid_asset or grid_file, not both");
    } else if (!IsAssetDigest(jet.grid_asset())) {
      c.Fail(Field(p, "grid_asset"), "must be \"sha256:\" and 64 lowercase hex digits (sorterctl upload FILE prints it)");
    }
  }
  if (!jet.grid_file().empty()) {
    if (s.run_case() != v1::Scenario::kSortingRun && s.run_case() != v1::Scenario::kSweep) {
      c.Fail(Field(p, "grid_file"), "only sorting runs (and sweeps of them) use a grid field");
    } else if (jet.grid_file().size() > 4096) {
      c.Fail(Field(p, "grid_file"), "at most 4096 characters");
    } else {
      c.AssetPath(Field(p, "grid_file"), jet.grid_file());
    }
  }
  if (!jet.has_analytic_twin_jet()) return;  // no source: the default analytic jet
  const std::string j = Field(p, "analytic_twin_jet");
  const v1::AnalyticTwinJet& t = jet.analytic_twin_jet();
  if (t.has_supply_pressure_gauge()) {
    c.Real(Field(j, "supply_pressure_gauge"), t.supply_pressure_gauge(), OC(0, 2e6), "Pa");
  }
  if (t.has_ambient_pressure()) c.Real(Field(j, "ambient_pressure"), t.ambient_pressure(), CC(1e4, 2e5), "Pa");
  if (t.has_supply_temperature()) {
    c.Real(Field(j, "supply_temperature"), t.supply_temperature(), CC(200, 400), "K");
  }
  if (t.has_exit_velocity()) c.Real(Field(j, "exit_velocity"), t.exit_velocity(), OC(0, 1000), "m/s");
  if (t.has_decay_constant()) c.Real(Field(j, "decay_constant"), t.decay_constant(), OC(0, 20), "");
  if (t.has_spread_rate()) c.Real(Field(j, "spread_rate"), t.spread_rate(), OC(0, 1), "");
  if (t.has_virtual_origin()) c.Real(Field(j, "virtual_origin"), t.virtual_origin(), CC(-0.05, 0.05), "m");
  if (t.has_field_length()) c.Real(Field(j, "field_length"), t.field_length(), OC(0, 1), "m");
  if (t.has_cutoff_fraction()) c.Real(Field(j, "cutoff_fraction"), t.cutoff_fraction(), OC(0, 0.5), "");
  c.Enum(Field(j, "source"), t.source(), v1::JetSource_descriptor(), false);
  if (t.source() == v1::JET_SOURCE_INCOMPRESSIBLE_ABSOLUTE && !t.has_exit_velocity()) {
    const double supply = t.has_supply_pressure_gauge() ? t.supply_pressure_gauge() : 1.5e5;
    const double ambient = t.has_ambient_pressure() ? t.ambient_pressure() : 101325.0;
    if (!(supply > ambient)) {
      c.Fail(Field(j, "supply_pressure_gauge"),
             "JET_SOURCE_INCOMPRESSIBLE_ABSOLUTE reads it as the absolute supply pressure: " + Num(supply) +
                 " Pa must exceed ambient_pressure (" + Num(ambient) + " Pa)");
    }
  }
}

void CheckAir(Checker& c, const std::string& p, const v1::Air& air) {
  if (air.has_density()) c.Real(Field(p, "density"), air.density(), OC(0, 10), "kg/m^3");
  if (air.has_viscosity()) c.Real(Field(p, "viscosity"), air.viscosity(), OC(0, 1e-3), "Pa s");
}

// A [min, max] pair whose upper bound is "at least the first field".
void CheckMinMax(Checker& c, const std::string& p, const char* min_name, double min, const char* max_name,
                 double max, double hi, const char* unit) {
  const bool min_ok = c.Real(Field(p, min_name), min, OC(0, hi), unit);
  Interval upper = CC(min_ok ? min : 0, hi);
  if (min_ok) {
    upper.lo_name = min_name;
  } else {
    upper.lo_closed = false;
  }
  c.Real(Field(p, max_name), max, upper, unit);
}

void CheckMaterial(Checker& c, const std::string& p, const v1::Material& m) {
  if (!IsMaterialName(m.name())) {
    c.Fail(Field(p, "name"), "must match [A-Za-z0-9_-]{1,64}, got \"" + m.name().substr(0, 80) + "\"");
  }
  if (m.has_density()) c.Real(Field(p, "density"), m.density(), OC(0, 25000), "kg/m^3");
  c.Enum(Field(p, "particle_class"), m.particle_class(), v1::ParticleClass_descriptor(), /*required=*/true);
  CheckMinMax(c, p, "mass_min", m.mass_min(), "mass_max", m.mass_max(), 1, "kg");
  CheckMinMax(c, p, "projection_area_min", m.projection_area_min(), "projection_area_max",
              m.projection_area_max(), 1, "m^2");
  if (m.has_area_orientation_ratio()) {
    c.Real(Field(p, "area_orientation_ratio"), m.area_orientation_ratio(), CC(1, 10), "");
  }
  if (m.has_representative_mass_count()) {
    c.Int(Field(p, "representative_mass_count"), m.representative_mass_count(), 1, 50);
  }
  const std::string reps = Field(p, "representatives");
  if (c.MaxSize(reps, m.representatives_size(), kMaxRepresentatives, "representatives")) {
    for (int i = 0; i < m.representatives_size(); ++i) {
      const v1::RepresentativeParticle& r = m.representatives(i);
      const std::string rp = Index(reps, i);
      c.Real(Field(rp, "mass"), r.mass(), OC(0, 1), "kg");
      CheckMinMax(c, rp, "projection_area_min", r.projection_area_min(), "projection_area_max",
                  r.projection_area_max(), 1, "m^2");
    }
  }
  // The range of a curve point is not documented in scenario.proto; we require what the
  // curve can mean: finite, non-negative speeds within the belt's range, ascending.
  const std::string curve = Field(p, "particle_velocity_curve");
  if (c.MaxSize(curve, m.particle_velocity_curve_size(), kMaxVelocityPoints, "points")) {
    for (int i = 0; i < m.particle_velocity_curve_size(); ++i) {
      const v1::VelocityPoint& pt = m.particle_velocity_curve(i);
      const std::string pp = Index(curve, i);
      const bool ok = c.Real(Field(pp, "belt_velocity"), pt.belt_velocity(), CC(0, 10), "m/s");
      c.Real(Field(pp, "particle_velocity"), pt.particle_velocity(), CC(0, 10), "m/s");
      if (ok && i > 0) {
        const double prev = m.particle_velocity_curve(i - 1).belt_velocity();
        if (!(prev < pt.belt_velocity())) {
          c.Fail(Field(pp, "belt_velocity"), "points must be in ascending belt velocity, got " +
                                                 Num(pt.belt_velocity()) + " after " + Num(prev));
        }
      }
    }
  }
}

void CheckSorting(Checker& c, const std::string& p, const v1::SortingSettings& s) {
  c.Enum(Field(p, "model"), s.model(), v1::SortingModel_descriptor(), false);
  c.Enum(Field(p, "valve_mode"), s.valve_mode(), v1::ValveMode_descriptor(), false);
  if (s.has_open_lag()) c.Real(Field(p, "open_lag"), s.open_lag(), CC(0, 0.1), "s");
  if (s.has_close_lag()) c.Real(Field(p, "close_lag"), s.close_lag(), CC(0, 0.1), "s");
  c.Enum(Field(p, "lagged_overlap"), s.lagged_overlap(), v1::LaggedOverlap_descriptor(), false);
}

// Search ranges of the optimiser. scenario.proto documents only their defaults; the
// bounds here keep every candidate inside the ranges of the fields they shift.
void CheckRange(Checker& c, const std::string& p, const v1::Range& r, const Interval& bounds, const char* unit) {
  const bool min_ok = c.Real(Field(p, "min"), r.min(), bounds, unit);
  const bool max_ok = c.Real(Field(p, "max"), r.max(), bounds, unit);
  if (min_ok && max_ok && !(r.min() <= r.max())) {
    c.Fail(p, "min must be <= max, got min " + Num(r.min()) + ", max " + Num(r.max()));
  }
}

void CheckAdjustment(Checker& c, const std::string& p, const v1::AdjustmentRun& a, const v1::Scenario& scenario) {
  const std::string bv = Field(p, "belt_velocities");
  if (c.MaxSize(bv, a.belt_velocities_size(), kMaxBeltVelocities, "values")) {
    for (int i = 0; i < a.belt_velocities_size(); ++i) c.Real(Index(bv, i), a.belt_velocities(i), OC(0, 10), "m/s");
  }
  if (a.has_integration()) {
    const std::string ip = Field(p, "integration");
    const v1::IntegrationSettings& in = a.integration();
    c.Enum(Field(ip, "integrator"), in.integrator(), v1::Integrator_descriptor(), false);
    if (in.has_time_step()) c.Real(Field(ip, "time_step"), in.time_step(), CC(1e-7, 1e-2), "s");
    if (in.has_relative_tolerance()) {
      c.Real(Field(ip, "relative_tolerance"), in.relative_tolerance(), CC(1e-13, 1e-1), "");
    }
    if (in.has_absolute_tolerance()) {
      c.Real(Field(ip, "absolute_tolerance"), in.absolute_tolerance(), CC(1e-16, 1e-1), "");
    }
  }
  if (a.has_genetic_algorithm()) {
    const std::string gp = Field(p, "genetic_algorithm");
    const v1::GeneticAlgorithm& ga = a.genetic_algorithm();
    if (ga.has_population()) c.Int(Field(gp, "population"), ga.population(), 4, kMaxPopulation);
    bool min_ok = true;
    if (ga.has_min_generations()) min_ok = c.Int(Field(gp, "min_generations"), ga.min_generations(), 1, 10000);
    if (ga.has_max_generations()) {
      const uint32_t lo = min_ok && ga.has_min_generations() ? ga.min_generations() : DefaultMinGenerations();
      c.Int(Field(gp, "max_generations"), ga.max_generations(), lo, 10000, "min_generations");
    }
    if (ga.has_stall_generations()) c.Int(Field(gp, "stall_generations"), ga.stall_generations(), 1, 10000);
    if (ga.has_function_tolerance()) {
      c.Real(Field(gp, "function_tolerance"), ga.function_tolerance(), CC(0, 1), "");
    }
  }
  if (a.has_weights()) {
    const std::string wp = Field(p, "weights");
    const v1::ObjectiveWeights& w = a.weights();
    if (w.has_distance()) c.Real(Field(wp, "distance"), w.distance(), CC(0, 1e6), "1/m");
    if (w.has_crossing()) c.Real(Field(wp, "crossing"), w.crossing(), CC(0, 1e6), "1/m");
    if (w.has_angle()) c.Real(Field(wp, "angle"), w.angle(), CC(0, 1e6), "1/deg");
    if (w.has_duration()) c.Real(Field(wp, "duration"), w.duration(), CC(0, 1e6), "1/s");
  }
  if (a.has_target_outlet_distance()) {
    c.Real(Field(p, "target_outlet_distance"), a.target_outlet_distance(), OC(0, 0.5), "m");
  }
  if (a.has_clearance()) CheckClearance(c, Field(p, "clearance"), a.clearance());
  if (a.has_opening_margin()) CheckOpeningMargin(c, Field(p, "opening_margin"), a.opening_margin(), scenario);
  c.Enum(Field(p, "representative_pairing"), a.representative_pairing(), v1::RepresentativePairing_descriptor(), false);
  if (a.has_drag_coefficient()) c.Real(Field(p, "drag_coefficient"), a.drag_coefficient(), OC(0, 10), "");
  if (a.has_delta_alpha_deg()) CheckRange(c, Field(p, "delta_alpha_deg"), a.delta_alpha_deg(), CC(-180, 180), "deg");
  if (a.has_delta_beta_deg()) CheckRange(c, Field(p, "delta_beta_deg"), a.delta_beta_deg(), CC(-180, 180), "deg");
  if (a.has_delta_x_c()) CheckRange(c, Field(p, "delta_x_c"), a.delta_x_c(), CC(-2.5, 2.5), "m");
  if (a.has_delta_x_n()) CheckRange(c, Field(p, "delta_x_n"), a.delta_x_n(), CC(-1.5, 1.5), "m");
  if (a.has_activation_duration()) {
    CheckRange(c, Field(p, "activation_duration"), a.activation_duration(), OC(0, 1), "s");
  }
  if (a.has_activation_offset()) {
    CheckRange(c, Field(p, "activation_offset"), a.activation_offset(), CC(0, 1), "s");
  }
  if (a.has_work_precision()) {
    const std::string wp = Field(p, "work_precision");
    const v1::WorkPrecisionStudy& s = a.work_precision();
    if (s.has_belt_velocity()) c.Real(Field(wp, "belt_velocity"), s.belt_velocity(), OC(0, 10), "m/s");
    if (!s.material().empty()) {
      std::string names;
      bool found = false;
      for (const v1::Material& m : scenario.materials()) {
        found = found || m.name() == s.material();
        if (!names.empty()) names += ", ";
        names += m.name();
      }
      if (!found) {
        c.Fail(Field(wp, "material"), "must name a material of the scenario (" + names + "), got \"" +
                                          s.material().substr(0, 80) + "\"");
      }
    }
    const std::string ts = Field(wp, "time_steps");
    if (c.MaxSize(ts, s.time_steps_size(), kMaxStudySteps, "values")) {
      for (int i = 0; i < s.time_steps_size(); ++i) c.Real(Index(ts, i), s.time_steps(i), CC(1e-7, 1e-2), "s");
    }
    const std::string tol = Field(wp, "tolerances");
    if (c.MaxSize(tol, s.tolerances_size(), kMaxStudySteps, "values")) {
      for (int i = 0; i < s.tolerances_size(); ++i) c.Real(Index(tol, i), s.tolerances(i), CC(1e-13, 1e-1), "");
    }
  }
}

void CheckScenario(Checker& c, const std::string& p, const v1::Scenario& s) {
  c.Text(Field(p, "name"), s.name(), kMaxScenarioNameChars);
  c.Text(Field(p, "description"), s.description(), kMaxDescriptionChars);
  if (s.has_threads()) c.Int(Field(p, "threads"), s.threads(), 0, 256);
  if (s.has_sorter()) CheckSorter(c, Field(p, "sorter"), s.sorter());
  if (s.has_jet()) CheckJet(c, Field(p, "jet"), s.jet(), s);
  if (s.has_air()) CheckAir(c, Field(p, "air"), s.air());
  const std::string mp = Field(p, "materials");
  // A scene names its particle materials in its own shapes (scene.proto), the calibration
  // kinds in their CalibrationMaterial, a convergence collision its own spheres; every
  // other run kind draws its particles from these.
  const bool own_particles = s.run_case() == v1::Scenario::kConvergence && s.convergence().has_collision();
  if (s.materials_size() == 0 && s.run_case() != v1::Scenario::kScene && !IsCalibrationKind(s) && !own_particles) {
    c.Fail(mp, "at least 1 material is required");
  } else if (c.MaxSize(mp, s.materials_size(), kMaxMaterials, "materials")) {
    std::set<std::string> names;
    for (int i = 0; i < s.materials_size(); ++i) {
      const std::string path = Index(mp, i);
      CheckMaterial(c, path, s.materials(i));
      if (IsMaterialName(s.materials(i).name()) && !names.insert(s.materials(i).name()).second) {
        c.Fail(Field(path, "name"), "must be unique in the scenario, \"" + s.materials(i).name() + "\" repeats");
      }
    }
  }
  if (s.has_sorting()) CheckSorting(c, Field(p, "sorting"), s.sorting());
  if (s.has_gravity()) c.Real(Field(p, "gravity"), s.gravity(), OC(0, 100), "m/s^2");

  switch (s.run_case()) {
    case v1::Scenario::kAdjustment: CheckAdjustment(c, Field(p, "adjustment"), s.adjustment(), s); break;
    case v1::Scenario::kTransport: CheckTransport(c, Field(p, "transport"), s.transport(), s); break;
    case v1::Scenario::kScene: CheckScene(c, Field(p, "scene"), s.scene(), s); break;
    case v1::Scenario::kSortingRun: CheckSortingRun(c, Field(p, "sorting_run"), s.sorting_run(), s); break;
    case v1::Scenario::kSweep: CheckSweep(c, Field(p, "sweep"), s.sweep(), s); break;
    case v1::Scenario::kStaticRepose:
      CheckStaticReposeRun(c, Field(p, "static_repose"), s.static_repose(), s);
      break;
    case v1::Scenario::kRotatingDrum:
      CheckRotatingDrumRun(c, Field(p, "rotating_drum"), s.rotating_drum(), s);
      break;
    case v1::Scenario::kPlateImpact: CheckPlateImpactRun(c, Field(p, "plate_impact"), s.plate_impact(), s); break;
    case v1::Scenario::kCalibration: CheckCalibrationRun(c, Field(p, "calibration"), s.calibration(), s); break;
    case v1::Scenario::kConvergence: CheckConvergence(c, Field(p, "convergence"), s.convergence(), s); break;
    case v1::Scenario::RUN_NOT_SET:
      c.Fail(Field(p, "run"), "required; supported kinds: " + RunKindNames());
      break;
  }
}

void CheckSpec(Checker& c, const v1::JobSpec& spec) {
  if (!spec.has_scenario()) {
    c.Fail("spec.scenario", "required");
  } else {
    CheckScenario(c, "spec.scenario", spec.scenario());
  }
  c.Int("spec.priority", spec.priority(), -100, 100);
  c.Text("spec.label", spec.label(), kMaxLabelChars);
}

}  // namespace

Status ValidateJobSpec(const v1::JobSpec& spec, const AssetPolicy& assets) {
  Checker c(assets);
  CheckSpec(c, spec);
  return c.Result();
}

Status ValidateScenario(const v1::Scenario& scenario, const std::string& path, const AssetPolicy& assets) {
  Checker c(assets);
  CheckScenario(c, path, scenario);
  return c.Result();
}

Status ValidateCreateJobRequest(const v1::CreateJobRequest& request, const AssetPolicy& assets) {
  Checker c(assets);
  if (!request.has_spec()) {
    c.Fail("spec", "required");
  } else {
    CheckSpec(c, request.spec());
  }
  c.Text("request_id", request.request_id(), kMaxRequestIdChars);
  return c.Result();
}

}  // namespace sorter::scenario

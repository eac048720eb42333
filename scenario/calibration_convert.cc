#include "scenario/calibration_convert.h"

#include "engine/dem/transport/builtin_clump_libraries.h"
#include "scenario/dem_settings_convert.h"

namespace sorter::scenario {
namespace {

namespace dem = engine::dem;

#define SORTER_OR(msg, field, fallback) ((msg).has_##field() ? (msg).field() : (fallback))

std::string CodeOr(const std::string& code, const std::string& fallback) { return code.empty() ? fallback : code; }

template <class Seeds>
void ToSeeds(const Seeds& in, std::vector<uint64_t>* out) {
  if (!in.empty()) out->assign(in.begin(), in.end());
}

template <class Seeds>
void FromSeeds(const std::vector<uint64_t>& in, Seeds* out) {
  for (uint64_t s : in) out->Add(s);
}

// calibration.proto: pair code by library ("B" brick, "SB" sand-lime brick and spheres).
bool ToParticles(const v1::CalibrationMaterial& m, const std::string& path, dem::CalibrationParticles* out,
                 std::string* error) {
  dem::CalibrationParticles p;
  p.pair_code = CodeOr(m.pair_code(), m.clump_library() == "brick" ? "B" : "SB");
  if (!m.clump_library().empty()) {
    if (const std::string e = dem::LoadBuiltinClumpLibrary(m.clump_library(), &p.library); !e.empty()) {
      *error = path + ".clump_library: " + e;
      return false;
    }
    p.library.density = SORTER_OR(m, library_density, p.library.density);
  } else {
    p.sphere_radius = SORTER_OR(m, sphere_radius, p.sphere_radius);
    p.sphere_density = SORTER_OR(m, sphere_density, p.sphere_density);
  }
  *out = std::move(p);
  return true;
}

v1::CalibrationMaterial FromParticles(const dem::CalibrationParticles& p, const v1::CalibrationMaterial& given) {
  v1::CalibrationMaterial m;
  m.set_clump_library(given.clump_library());
  m.set_pair_code(p.pair_code);
  if (given.clump_library().empty()) {
    m.set_sphere_radius(p.sphere_radius);
    m.set_sphere_density(p.sphere_density);
  } else {
    m.set_library_density(p.library.density);
  }
  return m;
}

// What every experiment takes from the scenario and its run: material, DEM, gravity, threads.
template <class Config>
bool ToCommon(const v1::Scenario& s, const v1::CalibrationMaterial& material, const v1::DemSettings& dem_settings,
              const std::string& path, Config* c, std::string* error) {
  if (!ToParticles(material, path + ".material", &c->particles, error)) return false;
  if (!ToDemSettings(dem_settings, &c->dem, error)) {
    *error = path + "." + *error;
    return false;
  }
  c->gravity = SORTER_OR(s, gravity, c->gravity);
  c->threads = static_cast<int>(SORTER_OR(s, threads, 0u));
  return true;
}

template <class Config>
void FromCommon(const Config& c, v1::Scenario* s) {
  s->clear_run();
  s->set_gravity(c.gravity);
  s->set_threads(static_cast<uint32_t>(c.threads));
}

void ToStaticSetup(const v1::StaticReposeSetup& s, dem::StaticReposeConfig* c) {
  c->floor_material = CodeOr(s.floor_material(), c->floor_material);
  c->cylinder_material = CodeOr(s.cylinder_material(), c->cylinder_material);
  c->cylinder_radius = SORTER_OR(s, cylinder_radius, c->cylinder_radius);
  c->cylinder_sphere_radius = SORTER_OR(s, cylinder_sphere_radius, c->cylinder_sphere_radius);
  c->fill_mass = SORTER_OR(s, fill_mass, c->fill_mass);
  c->settle_time = SORTER_OR(s, settle_time, c->settle_time);
  c->lift_speed = SORTER_OR(s, lift_speed, c->lift_speed);
  c->rest_time = SORTER_OR(s, rest_time, c->rest_time);
  c->floor_half_size = SORTER_OR(s, floor_half_size, c->floor_half_size);
  c->profile_bin_diameters = SORTER_OR(s, profile_bin_diameters, c->profile_bin_diameters);
  c->foot_height_diameters = SORTER_OR(s, foot_height_diameters, c->foot_height_diameters);
  c->fit_inner_fraction = SORTER_OR(s, fit_inner_fraction, c->fit_inner_fraction);
  ToSeeds(s.seeds(), &c->seeds);
}

v1::StaticReposeSetup FromStaticSetup(const dem::StaticReposeConfig& c) {
  v1::StaticReposeSetup s;
  s.set_floor_material(c.floor_material);
  s.set_cylinder_material(c.cylinder_material);
  s.set_cylinder_radius(c.cylinder_radius);
  s.set_cylinder_sphere_radius(c.cylinder_sphere_radius);
  s.set_fill_mass(c.fill_mass);
  s.set_settle_time(c.settle_time);
  s.set_lift_speed(c.lift_speed);
  s.set_rest_time(c.rest_time);
  s.set_floor_half_size(c.floor_half_size);
  s.set_profile_bin_diameters(c.profile_bin_diameters);
  s.set_foot_height_diameters(c.foot_height_diameters);
  s.set_fit_inner_fraction(c.fit_inner_fraction);
  FromSeeds(c.seeds, s.mutable_seeds());
  return s;
}

void ToDrumSetup(const v1::RotatingDrumSetup& s, dem::RotatingDrumConfig* c) {
  c->wall_material = CodeOr(s.wall_material(), c->wall_material);
  c->radius = SORTER_OR(s, radius, c->radius);
  c->depth = SORTER_OR(s, depth, c->depth);
  c->wall_segments = static_cast<int>(SORTER_OR(s, wall_segments, static_cast<uint32_t>(c->wall_segments)));
  c->fill_fraction = SORTER_OR(s, fill_fraction, c->fill_fraction);
  c->packing_fraction = SORTER_OR(s, packing_fraction, c->packing_fraction);
  if (!s.speeds_rpm().empty()) c->speeds_rpm.assign(s.speeds_rpm().begin(), s.speeds_rpm().end());
  c->settle_time = SORTER_OR(s, settle_time, c->settle_time);
  c->spin_up_revolutions = SORTER_OR(s, spin_up_revolutions, c->spin_up_revolutions);
  c->measure_time = SORTER_OR(s, measure_time, c->measure_time);
  c->sample_interval = SORTER_OR(s, sample_interval, c->sample_interval);
  c->profile_half_width = SORTER_OR(s, profile_half_width, c->profile_half_width);
  c->end_cap_sliding_friction = SORTER_OR(s, end_cap_sliding_friction, c->end_cap_sliding_friction);
  ToSeeds(s.seeds(), &c->seeds);
}

v1::RotatingDrumSetup FromDrumSetup(const dem::RotatingDrumConfig& c) {
  v1::RotatingDrumSetup s;
  s.set_wall_material(c.wall_material);
  s.set_radius(c.radius);
  s.set_depth(c.depth);
  s.set_wall_segments(static_cast<uint32_t>(c.wall_segments));
  s.set_fill_fraction(c.fill_fraction);
  s.set_packing_fraction(c.packing_fraction);
  for (double rpm : c.speeds_rpm) s.add_speeds_rpm(rpm);
  s.set_settle_time(c.settle_time);
  s.set_spin_up_revolutions(c.spin_up_revolutions);
  s.set_measure_time(c.measure_time);
  s.set_sample_interval(c.sample_interval);
  s.set_profile_half_width(c.profile_half_width);
  s.set_end_cap_sliding_friction(c.end_cap_sliding_friction);
  FromSeeds(c.seeds, s.mutable_seeds());
  return s;
}

void ToPlateSetup(const v1::PlateImpactSetup& s, dem::PlateImpactConfig* c) {
  c->plate_material = CodeOr(s.plate_material(), c->plate_material);
  c->plate_angle_deg = SORTER_OR(s, plate_angle_deg, c->plate_angle_deg);
  c->plate_length = SORTER_OR(s, plate_length, c->plate_length);
  c->plate_width = SORTER_OR(s, plate_width, c->plate_width);
  c->drop_mass = SORTER_OR(s, drop_mass, c->drop_mass);
  c->drop_height = SORTER_OR(s, drop_height, c->drop_height);
  c->block_width = SORTER_OR(s, block_width, c->block_width);
  if (s.box_edges_size() == 4) {
    for (int k = 0; k < 4; ++k) c->box_edges[k] = s.box_edges(k);
  }
  c->box_rim_z = SORTER_OR(s, box_rim_z, c->box_rim_z);
  c->max_time = SORTER_OR(s, max_time, c->max_time);
  ToSeeds(s.seeds(), &c->seeds);
}

v1::PlateImpactSetup FromPlateSetup(const dem::PlateImpactConfig& c) {
  v1::PlateImpactSetup s;
  s.set_plate_material(c.plate_material);
  s.set_plate_angle_deg(c.plate_angle_deg);
  s.set_plate_length(c.plate_length);
  s.set_plate_width(c.plate_width);
  s.set_drop_mass(c.drop_mass);
  s.set_drop_height(c.drop_height);
  s.set_block_width(c.block_width);
  for (double e : c.box_edges) s.add_box_edges(e);
  s.set_box_rim_z(c.box_rim_z);
  s.set_max_time(c.max_time);
  FromSeeds(c.seeds, s.mutable_seeds());
  return s;
}

dem::PairField ToPairField(v1::PairField f) {
  switch (f) {
    case v1::PAIR_FIELD_RESTITUTION: return dem::PairField::kRestitution;
    case v1::PAIR_FIELD_ROLLING_FRICTION: return dem::PairField::kRollingFriction;
    default: return dem::PairField::kSlidingFriction;
  }
}

v1::PairField FromPairField(dem::PairField f) {
  switch (f) {
    case dem::PairField::kRestitution: return v1::PAIR_FIELD_RESTITUTION;
    case dem::PairField::kSlidingFriction: return v1::PAIR_FIELD_SLIDING_FRICTION;
    case dem::PairField::kRollingFriction: return v1::PAIR_FIELD_ROLLING_FRICTION;
  }
  return v1::PAIR_FIELD_UNSPECIFIED;
}

std::vector<dem::ParameterFit> ToFits(const google::protobuf::RepeatedPtrField<v1::ParameterFit>& in) {
  std::vector<dem::ParameterFit> out;
  for (const v1::ParameterFit& f : in) out.push_back({{f.a(), f.b(), ToPairField(f.field())}, f.lo(), f.hi(), f.initial()});
  return out;
}

void FromFits(const std::vector<dem::ParameterFit>& in, google::protobuf::RepeatedPtrField<v1::ParameterFit>* out) {
  for (const dem::ParameterFit& f : in) {
    v1::ParameterFit* p = out->Add();
    p->set_a(f.parameter.a);
    p->set_b(f.parameter.b);
    p->set_field(FromPairField(f.parameter.field));
    p->set_lo(f.lo);
    p->set_hi(f.hi);
    p->set_initial(f.initial);
  }
}

void SetMeasurement(double value, double uncertainty, v1::CalibrationMeasurement* m) {
  m->set_value(value);
  m->set_uncertainty(uncertainty);
}

template <class Run, class Config, class ToSetup>
bool ToExperiment(const v1::Scenario& s, v1::Scenario::RunCase kind, const char* name, const Run& run, Config* out,
                  std::string* error, ToSetup to_setup) {
  if (s.run_case() != kind) {
    *error = std::string("scenario.run: not a `") + name + "` scenario";
    return false;
  }
  Config c;
  if (!ToCommon(s, run.material(), run.dem(), name, &c, error)) return false;
  to_setup(run.setup(), &c);
  *out = std::move(c);
  return true;
}

// The scenario of one experiment's config: `mutable_run` picks its run message.
template <class Config, class MutableRun, class SetupOf>
v1::Scenario FromExperimentScenario(const Config& c, const v1::Scenario& original, MutableRun mutable_run,
                                    SetupOf setup_of) {
  v1::Scenario given = original;
  const v1::CalibrationMaterial material = mutable_run(&given)->material();
  v1::Scenario s = original;  // name, description
  FromCommon(c, &s);
  auto* run = mutable_run(&s);
  *run->mutable_material() = FromParticles(c.particles, material);
  *run->mutable_dem() = FromDemSettings(c.dem);
  *run->mutable_setup() = setup_of(c);
  return s;
}

}  // namespace

bool ToStaticReposeConfig(const v1::Scenario& s, dem::StaticReposeConfig* out, std::string* error) {
  return ToExperiment(s, v1::Scenario::kStaticRepose, "static_repose", s.static_repose(), out, error, &ToStaticSetup);
}

bool ToRotatingDrumConfig(const v1::Scenario& s, dem::RotatingDrumConfig* out, std::string* error) {
  return ToExperiment(s, v1::Scenario::kRotatingDrum, "rotating_drum", s.rotating_drum(), out, error, &ToDrumSetup);
}

bool ToPlateImpactConfig(const v1::Scenario& s, dem::PlateImpactConfig* out, std::string* error) {
  return ToExperiment(s, v1::Scenario::kPlateImpact, "plate_impact", s.plate_impact(), out, error, &ToPlateSetup);
}

bool ToCalibrationJobConfig(const v1::Scenario& s, CalibrationJobConfig* out, std::string* error) {
  if (s.run_case() != v1::Scenario::kCalibration) {
    *error = "scenario.run: not a `calibration` scenario";
    return false;
  }
  const v1::CalibrationRun& r = s.calibration();
  CalibrationJobConfig c;
  if (!ToCommon(s, r.material(), r.dem(), "calibration", &c.static_repose, error) ||
      !ToCommon(s, r.material(), r.dem(), "calibration", &c.rotating_drum, error) ||
      !ToCommon(s, r.material(), r.dem(), "calibration", &c.plate_impact, error)) {
    return false;
  }
  ToStaticSetup(r.static_repose(), &c.static_repose);
  ToDrumSetup(r.rotating_drum(), &c.rotating_drum);
  ToPlateSetup(r.plate_impact(), &c.plate_impact);

  dem::CalibrationConfig& k = c.calibration;
  if (r.static_repose_fit().empty() && r.rotating_drum_fit().empty() && r.plate_impact_fit().empty()) {
    k = dem::SeedCalibrationConfig(c.static_repose.particles.pair_code, c.rotating_drum.wall_material);
  } else {
    k.static_repose = ToFits(r.static_repose_fit());
    k.drum = ToFits(r.rotating_drum_fit());
    k.plate = ToFits(r.plate_impact_fit());
  }
  k.start = c.static_repose.dem.pairs;
  const v1::CalibrationTargets& t = r.targets();
  k.targets.static_angle_deg = t.static_angle_deg().value();
  k.uncertainties.static_angle_deg = t.static_angle_deg().uncertainty();
  for (const v1::CalibrationMeasurement& m : t.drum_angles_deg()) {
    k.targets.drum_angles_deg.push_back(m.value());
    k.uncertainties.drum_angles_deg.push_back(m.uncertainty());
  }
  k.targets.plate_fractions = {t.plate_m1().value(), t.plate_m2().value()};
  k.uncertainties.plate_fractions = {t.plate_m1().uncertainty(), t.plate_m2().uncertainty()};
  const v1::NelderMeadSearch& n = r.search();
  k.search.max_evaluations = static_cast<int>(SORTER_OR(n, max_evaluations, static_cast<uint32_t>(k.search.max_evaluations)));
  k.search.initial_step = SORTER_OR(n, initial_step, k.search.initial_step);
  k.search.value_tolerance = SORTER_OR(n, value_tolerance, k.search.value_tolerance);
  k.search.extent_tolerance = SORTER_OR(n, extent_tolerance, k.search.extent_tolerance);
  k.search.start_grid = static_cast<int>(SORTER_OR(n, start_grid, static_cast<uint32_t>(k.search.start_grid)));
  k.sensitivity = r.sensitivity();
  *out = std::move(c);
  return true;
}

#undef SORTER_OR

v1::Scenario FromStaticReposeConfig(const dem::StaticReposeConfig& c, const v1::Scenario& original) {
  return FromExperimentScenario(
      c, original, [](v1::Scenario* s) { return s->mutable_static_repose(); }, &FromStaticSetup);
}

v1::Scenario FromRotatingDrumConfig(const dem::RotatingDrumConfig& c, const v1::Scenario& original) {
  return FromExperimentScenario(
      c, original, [](v1::Scenario* s) { return s->mutable_rotating_drum(); }, &FromDrumSetup);
}

v1::Scenario FromPlateImpactConfig(const dem::PlateImpactConfig& c, const v1::Scenario& original) {
  return FromExperimentScenario(
      c, original, [](v1::Scenario* s) { return s->mutable_plate_impact(); }, &FromPlateSetup);
}

v1::Scenario FromCalibrationJobConfig(const CalibrationJobConfig& c, const v1::Scenario& original) {
  v1::Scenario s = original;
  FromCommon(c.static_repose, &s);
  v1::CalibrationRun* run = s.mutable_calibration();
  *run->mutable_material() = FromParticles(c.static_repose.particles, original.calibration().material());
  *run->mutable_dem() = FromDemSettings(c.static_repose.dem);
  *run->mutable_static_repose() = FromStaticSetup(c.static_repose);
  *run->mutable_rotating_drum() = FromDrumSetup(c.rotating_drum);
  *run->mutable_plate_impact() = FromPlateSetup(c.plate_impact);
  const dem::CalibrationConfig& k = c.calibration;
  v1::CalibrationTargets* t = run->mutable_targets();
  SetMeasurement(k.targets.static_angle_deg, k.uncertainties.static_angle_deg, t->mutable_static_angle_deg());
  for (size_t i = 0; i < k.targets.drum_angles_deg.size(); ++i) {
    SetMeasurement(k.targets.drum_angles_deg[i], k.uncertainties.drum_angles_deg[i], t->add_drum_angles_deg());
  }
  SetMeasurement(k.targets.plate_fractions[0], k.uncertainties.plate_fractions[0], t->mutable_plate_m1());
  SetMeasurement(k.targets.plate_fractions[1], k.uncertainties.plate_fractions[1], t->mutable_plate_m2());
  FromFits(k.static_repose, run->mutable_static_repose_fit());
  FromFits(k.drum, run->mutable_rotating_drum_fit());
  FromFits(k.plate, run->mutable_plate_impact_fit());
  v1::NelderMeadSearch* n = run->mutable_search();
  n->set_max_evaluations(static_cast<uint32_t>(k.search.max_evaluations));
  n->set_initial_step(k.search.initial_step);
  n->set_value_tolerance(k.search.value_tolerance);
  n->set_extent_tolerance(k.search.extent_tolerance);
  n->set_start_grid(static_cast<uint32_t>(k.search.start_grid));
  run->set_sensitivity(k.sensitivity);
  return s;
}

}  // namespace sorter::scenario

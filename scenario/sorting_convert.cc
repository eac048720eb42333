#include "scenario/sorting_convert.h"

#include <algorithm>
#include <cmath>

#include "engine/dem/transport/builtin_clump_libraries.h"
#include "engine/fluid/grid_field.h"
#include "engine/sorting/run/sorting_setup.h"
#include "storage/grid_field_file.h"
#include "scenario/dem_settings_convert.h"
#include "scenario/scenario_convert.h"
#include "scenario/transport_convert.h"

namespace sorter::scenario {
namespace {

// The grid field of Scenario.jet.grid_file, read on this (the worker's) host.
bool LoadGridField(const v1::JetField& jet, const AssetPolicy& assets,
                   std::shared_ptr<const engine::fluid::SingleNozzleField>* out, std::string* error) {
  std::string path;
  const std::string given = jet.grid_asset().empty() ? jet.grid_file() : jet.grid_asset();
  const bool ok = jet.grid_asset().empty() ? ResolveAssetPath(assets, "jet.grid_file", given, &path, error)
                                           : ResolveAssetDigest(assets, "jet.grid_asset", given, &path, error);
  if (!ok) return false;
  if (!assets.load) return true;  // checked, not read (the server's cost estimate)
  storage::GridFieldRecord record;
  if (Status st = storage::ReadGridFieldFile(path, &record); !st.ok()) {
    *error = (jet.grid_asset().empty() ? "jet.grid_file: " : "jet.grid_asset: ") + st.ToString();
    return false;
  }
  engine::fluid::GridFieldData data{std::move(record.x), std::move(record.y), std::move(record.z), std::move(record.u)};
  std::shared_ptr<const engine::fluid::GridField> field;
  if (engine::EngineError e = engine::fluid::GridField::Create(std::move(data), &field); !e.ok()) {
    *error = (jet.grid_asset().empty() ? "jet.grid_file (" : "jet.grid_asset (") + given + "): " + e.message;
    return false;
  }
  *out = std::move(field);
  return true;
}

namespace es = engine::sorting;

#define SORTER_OR(msg, field, fallback) ((msg).has_##field() ? (msg).field() : (fallback))

Eigen::Vector3d ToVector(const v1::Vector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

void SetVector(const Eigen::Vector3d& v, v1::Vector3* out) {
  out->set_x(v.x());
  out->set_y(v.y());
  out->set_z(v.z());
}

const v1::Material* FindMaterial(const v1::Scenario& s, const std::string& name) {
  for (const v1::Material& m : s.materials()) {
    if (m.name() == name) return &m;
  }
  return nullptr;
}

// The feed with every field spelled out, by the transport rules (transport_convert.h) on
// a scenario that holds this run's feed entries.
v1::TransportRun EffectiveFeed(const v1::Scenario& s) {
  v1::Scenario view;
  *view.mutable_materials() = s.materials();
  *view.mutable_transport()->mutable_feed() = s.sorting_run().feed();
  return EffectiveTransportFeeds(view);
}

// The adjustment study config of this scenario (scenario_convert.h): jet, nozzle bar
// outlets, initial arrangement, materials, optimiser. Only the GA settings of
// AdjustmentRunRef apply; the run fills belt velocity and materials itself.
bool AdjustmentOf(const v1::Scenario& s, engine::AdjustmentStudyConfig* out, std::string* error) {
  v1::Scenario view = s;
  view.clear_run();
  v1::AdjustmentRun* a = view.mutable_adjustment();
  const v1::AdjustmentRunRef& ref = s.sorting_run().adjustment();
  v1::GeneticAlgorithm* ga = a->mutable_genetic_algorithm();
  if (ref.has_population()) ga->set_population(ref.population());
  if (ref.has_max_generations()) ga->set_max_generations(ref.max_generations());
  if (ref.has_clearance()) a->set_clearance(ref.clearance());
  if (ref.has_opening_margin()) a->set_opening_margin(ref.opening_margin());
  a->mutable_work_precision()->set_enabled(false);
  if (!ToAdjustmentStudyConfig(view, out, error)) return false;
  out->ga.min_generations = std::min(out->ga.min_generations, out->ga.max_generations);
  return true;
}

es::SortingModelKind ToModel(v1::SortingModel m) {
  switch (m) {
    case v1::SORTING_MODEL_LINE_SCAN: return es::SortingModelKind::kLineScan;
    case v1::SORTING_MODEL_IDEAL_CONSTANT_VELOCITY: return es::SortingModelKind::kIdealConstantVelocity;
    default: return es::SortingModelKind::kTracking;
  }
}

v1::SortingModel FromModel(es::SortingModelKind m) {
  switch (m) {
    case es::SortingModelKind::kLineScan: return v1::SORTING_MODEL_LINE_SCAN;
    case es::SortingModelKind::kTracking: return v1::SORTING_MODEL_TRACKING;
    case es::SortingModelKind::kIdealConstantVelocity: return v1::SORTING_MODEL_IDEAL_CONSTANT_VELOCITY;
  }
  return v1::SORTING_MODEL_UNSPECIFIED;
}

}  // namespace

double BallisticAcceptX(double belt_velocity, double accept_z, double gravity) {
  return belt_velocity * std::sqrt(2.0 * std::fabs(accept_z) / gravity);
}

bool ToSortingRunConfig(const v1::Scenario& s, es::SortingRunConfig* out, std::string* error,
                        const AssetPolicy& assets) {
  if (s.run_case() != v1::Scenario::kSortingRun) {
    *error = "scenario.run: not a `sorting` scenario (sorting_run)";
    return false;
  }
  const v1::SortingRun& r = s.sorting_run();
  es::SortingRunConfig c;
  c.seed = SORTER_OR(s, seed, c.seed);
  c.threads = static_cast<int>(SORTER_OR(s, threads, 0u));
  c.gravity = SORTER_OR(s, gravity, c.gravity);

  c.geometry = SorterGeometryOf(s);
  engine::geometry::SorterSceneGeometryConfig& g = c.geometry;
  g.belt_velocity = SORTER_OR(r, belt_velocity, g.belt_velocity);

  const v1::TransportRun feed = EffectiveFeed(s);
  c.materials.clear();
  for (int i = 0; i < feed.feed_size(); ++i) {
    const v1::TransportFeed& f = feed.feed(i);
    const std::string path = "sorting_run.feed[" + std::to_string(i) + "]";
    const v1::Material* material = FindMaterial(s, f.material());
    if (material == nullptr) {
      *error = path + ".material: no scenario material \"" + f.material() + "\"";
      return false;
    }
    es::SortingMaterial m;
    m.name = f.material();
    m.pair_code = f.pair_code();
    m.mass_fraction = f.mass_fraction();
    m.reject = material->particle_class() == v1::PARTICLE_CLASS_REJECT;
    if (const std::string e = engine::dem::LoadBuiltinClumpLibrary(f.clump_library(), &m.library); !e.empty()) {
      *error = path + ".clump_library: " + e;
      return false;
    }
    if (material->has_density()) m.library.density = material->density();
    c.materials.push_back(std::move(m));
  }
  c.mass_flow = SORTER_OR(r, mass_flow, c.mass_flow);
  for (int i = 0; i < r.particles_size(); ++i) {
    const v1::SortingParticle& p = r.particles(i);
    es::SortingParticle q;
    q.material = -1;
    for (size_t m = 0; m < c.materials.size(); ++m) {
      if (c.materials[m].name == p.material()) q.material = static_cast<int>(m);
    }
    if (q.material < 0) {
      *error = "sorting_run.particles[" + std::to_string(i) + "].material: \"" + p.material() + "\" is not fed";
      return false;
    }
    q.template_index = static_cast<int>(p.template_index());
    q.position = ToVector(p.position());
    q.velocity = ToVector(p.velocity());
    c.particles.push_back(q);
  }
  if (!ToDemSettings(r.dem(), &c.dem, error)) {
    *error = "sorting_run." + *error;
    return false;
  }
  if (r.has_feed_box()) {
    c.feed_box.min = ToVector(r.feed_box().min());
    c.feed_box.max = ToVector(r.feed_box().max());
  }

  if (!AdjustmentOf(s, &c.adjustment, error)) return false;
  c.representative_pairing = ToPairing(s.sorting_run().adjustment().representative_pairing());
  c.jet = c.adjustment.jet;
  const v1::NozzleBar& nb = s.sorter().nozzle_bar();
  c.nozzle_count = static_cast<int>(SORTER_OR(nb, nozzle_count, static_cast<uint32_t>(c.nozzle_count)));
  c.nozzle_pitch = SORTER_OR(nb, pitch, c.nozzle_pitch);
  c.air_density = SORTER_OR(s.air(), density, c.air_density);
  c.air_viscosity = SORTER_OR(s.air(), viscosity, c.air_viscosity);
  c.drag_area = r.drag_area() == v1::DRAG_AREA_EQUIVALENT_SPHERE ? es::DragAreaKind::kEquivalentSphere
                                                                 : es::DragAreaKind::kProjection;

  es::SortingArrangement& a = c.arrangement;
  a.nozzle = c.adjustment.nozzle;
  a.reject = c.adjustment.reject;
  a.accept = c.adjustment.accept;
  if (r.arrangement() == v1::ARRANGEMENT_MODE_EXPLICIT) {
    c.arrangement_source = es::ArrangementSource::kExplicit;
    const v1::SortingArrangement& e = r.explicit_arrangement();
    a.nozzle.x = e.nozzle_x();
    a.nozzle.jet_angle_deg = e.jet_angle_deg();
    a.reject.x = e.reject_x();
    a.reject.opening_angle_deg = e.opening_angle_deg();
    a.accept_x = e.accept_x();
    a.activation_x = e.activation_x();
    a.activation_duration = e.activation_duration();
  } else {
    c.arrangement_source = es::ArrangementSource::kOptimiseAtMeasuredVelocity;
    a.accept_x = BallisticAcceptX(g.belt_velocity, a.accept.z, c.gravity);
    a.activation_x = kWarmupActivationX;
    a.activation_duration = kWarmupActivationDuration;
  }

  c.model = ToModel(s.sorting().model());
  const v1::Detection& d = r.detection();
  es::DetectionSettings& det = c.detection;
  det.detect_x = SORTER_OR(d, detect_x, det.detect_x);
  det.camera_length = SORTER_OR(d, camera_length, det.camera_length);
  det.frame_rate = SORTER_OR(d, frame_rate, det.frame_rate);
  det.mean_particle_velocity = SORTER_OR(d, mean_particle_velocity, det.mean_particle_velocity);
  det.position_noise = SORTER_OR(d, position_noise, det.position_noise);
  det.misclassification = SORTER_OR(d, misclassification, det.misclassification);
  det.tracking_measurement_sigma = SORTER_OR(d, tracking_measurement_sigma, det.tracking_measurement_sigma);
  det.max_nozzles = static_cast<int>(SORTER_OR(d, max_nozzles, static_cast<uint32_t>(det.max_nozzles)));
  const v1::SortingSettings& so = s.sorting();
  c.valves.mode = so.valve_mode() == v1::VALVE_MODE_LAGGED ? es::ValveMode::kLagged : es::ValveMode::kInstantaneous;
  c.valves.open_lag = SORTER_OR(so, open_lag, c.valves.open_lag);
  c.valves.close_lag = SORTER_OR(so, close_lag, c.valves.close_lag);
  c.valves.lagged_overlap =
      so.lagged_overlap() == v1::LAGGED_OVERLAP_MERGE ? es::LaggedOverlap::kMerge : es::LaggedOverlap::kNarrow;
  c.valves.permanently_open = SORTER_OR(r, permanently_open, c.valves.permanently_open);

  c.duration = SORTER_OR(r, duration, c.duration);
  c.warmup = SORTER_OR(r, warmup, c.warmup);
  c.rate_sample_interval = SORTER_OR(r, rate_sample_interval, c.rate_sample_interval);
  c.target_interval_width = SORTER_OR(r, target_interval_width, c.target_interval_width);
  c.recheck_sample = static_cast<int>(SORTER_OR(r, recheck_sample, static_cast<uint32_t>(c.recheck_sample)));
  c.shadow_predictions = SORTER_OR(r, shadow_predictions, c.shadow_predictions);
  c.snapshot_interval = SORTER_OR(r, snapshot_interval, c.snapshot_interval);
  c.containers = r.containers() == v1::CONTAINER_MODEL_WALLED ? es::ContainerModel::kWalled
                                                              : es::ContainerModel::kCapturePlanes;
  // A run that can never fire a valve never reads its air field (PHYSICS.md §7), so a
  // large imported grid costs it nothing.
  const bool gridded = !s.jet().grid_file().empty() || !s.jet().grid_asset().empty();
  if (gridded && es::SortingRunCanFire(c) && !LoadGridField(s.jet(), assets, &c.field, error))
    return false;
  *out = std::move(c);
  return true;
}

#undef SORTER_OR

v1::Scenario FromSortingRunConfig(const es::SortingRunConfig& c, const v1::Scenario& original) {
  v1::Scenario s = original;  // name, description, material records
  s.clear_run();
  s.set_seed(c.seed);
  s.set_threads(static_cast<uint32_t>(c.threads));
  s.set_gravity(c.gravity);

  const engine::geometry::SorterSceneGeometryConfig& g = c.geometry;
  v1::Sorter* sorter = s.mutable_sorter();
  sorter->mutable_belt()->set_length(g.belt_length);
  sorter->mutable_belt()->set_width(g.belt_width);
  sorter->mutable_belt()->set_side_wall_height(g.side_wall_height);
  v1::Chute* ch = sorter->mutable_chute();
  ch->set_length(g.chute_length);
  ch->set_angle_deg(g.chute_angle_deg);
  ch->set_lower_edge_x(g.chute_lower_edge_x);
  ch->set_lower_edge_z(g.chute_lower_edge_z);
  // The initial arrangement (what the optimiser starts from; with EXPLICIT the scenario's
  // own, unused): the adjustment config holds it as the scenario gave it.
  const engine::AdjustmentStudyConfig& adj = c.adjustment;
  v1::NozzleBar* nb = sorter->mutable_nozzle_bar();
  nb->set_nozzle_count(static_cast<uint32_t>(c.nozzle_count));
  nb->set_pitch(c.nozzle_pitch);
  nb->set_outlet_diameter(c.jet.outlet_diameter);
  nb->set_outlet_spacing(c.jet.outlet_spacing);
  nb->set_x(adj.nozzle.x);
  nb->set_z(adj.nozzle.z);
  nb->set_jet_angle_deg(adj.nozzle.jet_angle_deg);
  v1::RejectContainer* rc = sorter->mutable_reject_container();
  rc->set_x(adj.reject.x);
  rc->set_z(adj.reject.z);
  rc->set_opening_angle_deg(adj.reject.opening_angle_deg);
  rc->set_opening_length(adj.reject.opening_length);
  rc->set_depth(adj.reject.depth);
  v1::AcceptContainer* ac = sorter->mutable_accept_container();
  ac->set_z(adj.accept.z);
  ac->set_opening_width(adj.accept.opening_width);
  ac->set_depth(adj.accept.depth);

  SetAnalyticTwinJet(c.jet, s.mutable_jet()->mutable_analytic_twin_jet());
  s.mutable_air()->set_density(c.air_density);
  s.mutable_air()->set_viscosity(c.air_viscosity);

  v1::SortingSettings* so = s.mutable_sorting();
  so->set_model(FromModel(c.model));
  so->set_valve_mode(c.valves.mode == es::ValveMode::kLagged ? v1::VALVE_MODE_LAGGED : v1::VALVE_MODE_INSTANTANEOUS);
  so->set_open_lag(c.valves.open_lag);
  so->set_close_lag(c.valves.close_lag);
  so->set_lagged_overlap(c.valves.lagged_overlap == es::LaggedOverlap::kMerge ? v1::LAGGED_OVERLAP_MERGE
                                                                              : v1::LAGGED_OVERLAP_NARROW);

  v1::SortingRun* r = s.mutable_sorting_run();
  r->set_belt_velocity(g.belt_velocity);
  r->set_mass_flow(c.mass_flow);
  const v1::TransportRun feed = original.run_case() == v1::Scenario::kSortingRun ? EffectiveFeed(original)
                                                                                 : v1::TransportRun();
  WriteFeedRows(c.materials, feed, r->mutable_feed(), &s);
  *r->mutable_dem() = FromDemSettings(c.dem);
  r->set_duration(c.duration);
  r->set_warmup(c.warmup);
  SetVector(c.feed_box.min, r->mutable_feed_box()->mutable_min());
  SetVector(c.feed_box.max, r->mutable_feed_box()->mutable_max());
  if (c.arrangement_source == es::ArrangementSource::kExplicit) {
    r->set_arrangement(v1::ARRANGEMENT_MODE_EXPLICIT);
    v1::SortingArrangement* e = r->mutable_explicit_arrangement();
    e->set_nozzle_x(c.arrangement.nozzle.x);
    e->set_jet_angle_deg(c.arrangement.nozzle.jet_angle_deg);
    e->set_reject_x(c.arrangement.reject.x);
    e->set_opening_angle_deg(c.arrangement.reject.opening_angle_deg);
    e->set_accept_x(c.arrangement.accept_x);
    e->set_activation_x(c.arrangement.activation_x);
    e->set_activation_duration(c.arrangement.activation_duration);
  } else {
    r->set_arrangement(v1::ARRANGEMENT_MODE_OPTIMISE);
    r->mutable_adjustment()->set_population(static_cast<uint32_t>(adj.ga.population));
    r->mutable_adjustment()->set_max_generations(static_cast<uint32_t>(adj.ga.max_generations));
    r->mutable_adjustment()->set_representative_pairing(FromPairing(c.representative_pairing));
    r->mutable_adjustment()->set_clearance(adj.clearance);
    r->mutable_adjustment()->set_opening_margin(adj.opening_margin);
  }
  const es::DetectionSettings& d = c.detection;
  v1::Detection* det = r->mutable_detection();
  det->set_detect_x(d.detect_x);
  det->set_camera_length(d.camera_length);
  det->set_frame_rate(d.frame_rate);
  det->set_mean_particle_velocity(d.mean_particle_velocity);
  det->set_position_noise(d.position_noise);
  det->set_misclassification(d.misclassification);
  det->set_tracking_measurement_sigma(d.tracking_measurement_sigma);
  det->set_max_nozzles(static_cast<uint32_t>(d.max_nozzles));
  r->set_permanently_open(c.valves.permanently_open);
  r->set_drag_area(c.drag_area == es::DragAreaKind::kEquivalentSphere ? v1::DRAG_AREA_EQUIVALENT_SPHERE
                                                                      : v1::DRAG_AREA_PROJECTION);
  r->set_rate_sample_interval(c.rate_sample_interval);
  r->set_target_interval_width(c.target_interval_width);
  r->set_recheck_sample(static_cast<uint32_t>(c.recheck_sample));
  r->set_shadow_predictions(c.shadow_predictions);
  r->set_snapshot_interval(c.snapshot_interval);
  r->set_containers(c.containers == es::ContainerModel::kWalled ? v1::CONTAINER_MODEL_WALLED
                                                                : v1::CONTAINER_MODEL_CAPTURE_PLANES);
  for (const es::SortingParticle& p : c.particles) {
    v1::SortingParticle* q = r->add_particles();
    q->set_material(c.materials[static_cast<size_t>(p.material)].name);
    q->set_template_index(static_cast<uint32_t>(p.template_index));
    SetVector(p.position, q->mutable_position());
    SetVector(p.velocity, q->mutable_velocity());
  }
  return s;
}

}  // namespace sorter::scenario

#include "engine/sorting/run/sorting_setup.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "engine/adjust/adjustment_study.h"
#include "engine/adjust/sorter_geometry_2d.h"
#include "engine/sorting/run/container_walls.h"
#include "engine/fluid/analytic_twin_jet_field.h"
#include "engine/fluid/drag_law.h"
#include "engine/core/format.h"

namespace sorter::engine::sorting {
namespace {

bool Finite(double v) { return std::isfinite(v); }

EngineError CheckRange(double v, double lo, double hi, const char* field, const char* unit) {
  if (!Finite(v) || v < lo || v > hi) return EngineError::Invalid(Format("%s: %g %s is outside [%g, %g]", field, v, unit, lo, hi));
  return EngineError::Ok();
}

// The belt as a slab in the x-z plane: containers must keep clear of it.
Quad BeltQuad(const SortingRunConfig& c) {
  const double l = c.geometry.belt_length;
  return {Eigen::Vector2d(-l, 0.0), Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.0, -0.01), Eigen::Vector2d(-l, -0.01)};
}

}  // namespace

void EffectiveDragAreas(const SortingRunConfig& c, const ShapeData& d, double* lo, double* hi) {
  // Re at the target outlet distance on the axis of the jet that fires (an imported grid
  // that does not reach there falls back to the analytic jet's speed).
  const double grid_u = JetSlice2D(TwinJet(c.jet), JetPose::FromAngle(0.0, 0.0, 0.0), c.field)
                            .AxisSpeed(c.adjustment.target_outlet_distance);
  const double u = grid_u > 0.0 ? grid_u : TwinJet(c.jet).SliceSpeed(c.adjustment.target_outlet_distance, 0.0);
  const double re = c.air_density * d.equivalent_diameter() * u / c.air_viscosity;
  const double equivalent = 0.25 * std::numbers::pi * d.equivalent_diameter() * d.equivalent_diameter();
  *lo = std::numeric_limits<double>::infinity();
  *hi = 0.0;
  for (double area : d.projection_table().area) {
    const double cd_area = fluid::HolzerSommerfeldCd(re, d.sphericity(), equivalent / area) *
                           (c.drag_area == DragAreaKind::kProjection ? area : equivalent);
    *lo = std::min(*lo, cd_area);
    *hi = std::max(*hi, cd_area);
  }
}

double MaxParticleVelocity(double belt_velocity) { return 1.5 * belt_velocity + 0.5; }

EngineError ValidateArrangement(const SortingRunConfig& c, const SortingArrangement& a, const char* where) {
  const std::string p = where;
  // The nozzle bar must blow into the free-flight region: downstream of the edge and below
  // the belt surface, above the accept opening.
  if (!Finite(a.nozzle.x) || a.nozzle.x <= 0.0 || a.nozzle.x > 1.0) {
    return EngineError::Invalid(Format("%s.nozzle.x: %g m puts the nozzle bar outside the domain; allowed (0, 1] m "
                                       "downstream of the belt edge", where, a.nozzle.x));
  }
  if (!Finite(a.nozzle.z) || a.nozzle.z >= 0.0 || a.nozzle.z <= a.accept.z) {
    return EngineError::Invalid(Format("%s.nozzle.z: %g m puts the nozzle bar outside the domain; allowed between the "
                                       "accept opening (%g m) and the belt surface (0 m)", where, a.nozzle.z, a.accept.z));
  }
  if (!Finite(a.nozzle.jet_angle_deg) || std::abs(a.nozzle.jet_angle_deg) > 90.0) {
    return EngineError::Invalid(p + ".nozzle.jet_angle_deg: must be in [-90, 90]");
  }
  if (!Finite(a.reject.opening_angle_deg) || !(a.reject.opening_angle_deg > 0.0 && a.reject.opening_angle_deg < 180.0)) {
    return EngineError::Invalid(p + ".reject.opening_angle_deg: must be in (0, 180)");
  }
  if (!(a.reject.opening_length > 0.0) || !(a.reject.depth > 0.0) || !(a.accept.opening_width > 0.0) ||
      !(a.accept.depth > 0.0)) {
    return EngineError::Invalid(p + ": container opening lengths and depths must be > 0");
  }
  const Quad belt = BeltQuad(c);
  const Quad reject = RejectContainerQuad(a.reject);
  if (QuadGap(reject, belt) <= 0.0) {
    return EngineError::Invalid(Format("%s.reject: the reject container (pivot x = %g m, z = %g m, alpha = %g deg) "
                                       "intersects the belt (x in [%g, 0] m, z in [-0.01, 0] m)",
                                       where, a.reject.x, a.reject.z, a.reject.opening_angle_deg, -c.geometry.belt_length));
  }
  if (QuadGap(AcceptContainerQuad(a.accept, a.accept_x), belt) <= 0.0) {
    return EngineError::Invalid(Format("%s.accept: the accept container (x = %g m, z = %g m) intersects the belt",
                                       where, a.accept_x, a.accept.z));
  }
  if (EngineError e = CheckRange(a.activation_x, 0.0, 1.0, (p + ".activation_x").c_str(), "m"); !e.ok()) return e;
  if (!Finite(a.activation_duration) || !(a.activation_duration > 0.0) || a.activation_duration > 0.1) {
    return EngineError::Invalid(p + ".activation_duration: must be in (0, 0.1] s");
  }
  return EngineError::Ok();
}

EngineError ValidateSortingRun(const SortingRunConfig& c) {
  if (c.materials.empty()) return EngineError::Invalid("sorting.materials: at least one material is required");
  double fractions = 0.0;
  for (size_t i = 0; i < c.materials.size(); ++i) {
    const SortingMaterial& m = c.materials[i];
    if (m.library.templates.empty()) {
      return EngineError::Invalid(Format("sorting.materials[%zu] (%s): the clump library is empty", i, m.name.c_str()));
    }
    if (!(m.library.density > 0.0)) return EngineError::Invalid(Format("sorting.materials[%zu].density: must be > 0", i));
    fractions += m.mass_fraction;
  }
  if (c.mass_flow > 0.0 && std::abs(fractions - 1.0) > 1e-6) {
    return EngineError::Invalid(Format("sorting.materials: mass fractions sum to %g, not 1", fractions));
  }
  if (!Finite(c.mass_flow) || c.mass_flow < 0.0 || c.mass_flow > 5.0) {
    return EngineError::Invalid("sorting.mass_flow: must be in [0, 5] kg/s");
  }
  if (c.mass_flow == 0.0 && c.particles.empty()) {
    return EngineError::Invalid("sorting: mass_flow is 0 and no particles are placed; nothing would be sorted");
  }
  for (size_t k = 0; k < c.particles.size(); ++k) {
    const SortingParticle& p = c.particles[k];
    if (p.material < 0 || p.material >= static_cast<int>(c.materials.size())) {
      return EngineError::Invalid(Format("sorting.particles[%zu].material: no such material", k));
    }
    const int n = static_cast<int>(c.materials[p.material].library.templates.size());
    if (p.template_index < 0 || p.template_index >= n) {
      return EngineError::Invalid(Format("sorting.particles[%zu].template_index: %d is outside [0, %d]", k,
                                         p.template_index, n - 1));
    }
  }
  if (c.containers != ContainerModel::kCapturePlanes && c.containers != ContainerModel::kWalled) {
    return EngineError::Invalid("sorting.containers: unknown value; allowed: capture_planes, walled");
  }
  if (c.containers == ContainerModel::kWalled && c.arrangement_source != ArrangementSource::kExplicit) {
    return EngineError::Invalid("sorting.containers: walled containers need an explicit arrangement (their walls are "
                                "built with the DEM world, before the warm-up that the adaptive arrangement waits for)");
  }
  if (!(c.duration > 0.0) || !Finite(c.duration)) return EngineError::Invalid("sorting.duration: must be > 0 s");
  if (!(c.warmup >= 0.0 && c.warmup < c.duration)) {
    return EngineError::Invalid("sorting.warmup: must be in [0, duration)");
  }
  if (!(c.rate_sample_interval > 0.0)) return EngineError::Invalid("sorting.rate_sample_interval: must be > 0 s");
  if (!(c.target_interval_width >= 0.0 && c.target_interval_width <= 1.0)) {
    return EngineError::Invalid("sorting.target_interval_width: must be in [0, 1]");
  }
  if (c.nozzle_count < 1 || !(c.nozzle_pitch > 0.0)) {
    return EngineError::Invalid("sorting.nozzle_bar: nozzle_count >= 1 and pitch > 0 required");
  }
  if (c.threads < 1) return EngineError::Invalid("sorting.threads: must be >= 1");
  const DetectionSettings& d = c.detection;
  if (EngineError e = CheckRange(d.detect_x, -c.geometry.belt_length, 0.0, "sorting.detection.detect_x", "m"); !e.ok()) return e;
  if (d.max_nozzles < 1 || d.max_nozzles > 3) return EngineError::Invalid("sorting.detection.max_nozzles: must be in [1, 3]");
  if (EngineError e = CheckRange(d.misclassification, 0.0, 0.5, "sorting.detection.misclassification", ""); !e.ok()) return e;
  if (EngineError e = CheckRange(d.position_noise, 0.0, 0.01, "sorting.detection.position_noise", "m"); !e.ok()) return e;
  if (c.model == SortingModelKind::kTracking) {
    const double v_max = MaxParticleVelocity(c.geometry.belt_velocity);
    const double minimum = 2.0 * v_max / d.camera_length;
    if (!(d.camera_length > 0.0) || d.detect_x - d.camera_length < -c.geometry.belt_length) {
      return EngineError::Invalid("sorting.detection.camera_length: the camera area must lie on the belt");
    }
    if (!(d.frame_rate >= minimum)) {
      return EngineError::Invalid(Format("sorting.detection.frame_rate: %g Hz is too low to see a particle twice in the "
                                         "%g m camera area at up to %.3g m/s; at least %.4g Hz",
                                         d.frame_rate, d.camera_length, v_max, minimum));
    }
  }
  if (c.valves.mode == ValveMode::kLagged && (!(c.valves.open_lag >= 0.0) || !(c.valves.close_lag >= 0.0))) {
    return EngineError::Invalid("sorting.valves: open_lag and close_lag must be >= 0 s");
  }
  if (EngineError e = fluid::ValidateTwinJetConfig(c.jet, "sorting.jet"); !e.ok()) return e;
  if (!(c.air_density > 0.0) || !(c.air_viscosity > 0.0)) {
    return EngineError::Invalid("sorting.air: density and viscosity must be > 0");
  }
  return ValidateArrangement(c, c.arrangement, "sorting.arrangement");
}

EngineError BuildSortingModel(const SortingRunConfig& c, const SortingShapes& shapes, dem::DemModel* out) {
  dem::DemModelConfig m;
  m.materials = shapes.codes;
  m.shapes = shapes.shapes;
  geometry::SorterSceneGeometryConfig g = c.geometry;
  g.belt_material = kSortingBeltCode;
  g.wall_material = kSortingWallCode;
  g.chute_side_walls = true;
  if (geometry::Status s = geometry::BuildSorterSceneGeometry(g, &m.walls); !s.ok()) {
    return EngineError::Invalid("sorter geometry: " + s.message);
  }
  if (c.containers == ContainerModel::kWalled) {
    int next_id = 0;
    for (const geometry::Plate& p : m.walls.plates) next_id = std::max(next_id, p.properties.id.value + 1);
    for (const geometry::TriangleMesh& t : m.walls.meshes) next_id = std::max(next_id, t.properties.id.value + 1);
    AppendContainerWalls(ContainerCaptureConfigOf(c, c.arrangement), kSortingWallCode, next_id, &m.walls);
    for (size_t k = m.walls.plates.size() - kContainerWallCount; k < m.walls.plates.size(); ++k) {
      if (geometry::Status s = geometry::ValidatePlate(m.walls.plates[k]); !s.ok()) {
        return EngineError::Invalid("sorting.containers: " + s.message);
      }
    }
  }
  dem::ApplyDemSettings(c.dem, Eigen::Vector3d(0.0, 0.0, -c.gravity), &m);
  // Downstream far enough for any container the optimiser may place (its pivot moves at
  // most 0.3 m, GeometryBounds); down to just below the lowest container: a particle that
  // falls past both openings is lost there.
  const SortingArrangement& a = c.arrangement;
  const double lowest = std::min(a.accept.z - a.accept.depth, a.reject.z - a.reject.opening_length - a.reject.depth);
  const double x_min = std::min(-g.belt_length, c.feed_box.min.x()) - 0.05;
  double z_max = c.feed_box.max.z() + 0.05;
  for (const SortingParticle& p : c.particles) z_max = std::max(z_max, p.position.z() + 0.05);
  m.domain.min = Eigen::Vector3d(x_min, -0.05, std::min(a.accept.z, lowest) - 0.01);
  m.domain.max = Eigen::Vector3d(1.5, g.belt_width + 0.05, z_max);
  return dem::DemModel::Build(std::move(m), out);
}

ContainerCaptureConfig ContainerCaptureConfigOf(const SortingRunConfig& config, const SortingArrangement& a) {
  const double y_centre = 0.5 * config.geometry.belt_width;
  const double half_bar = 0.5 * config.nozzle_count * config.nozzle_pitch;
  ContainerCaptureConfig cc;
  cc.reject = a.reject;
  cc.accept = a.accept;
  cc.accept_x = a.accept_x;
  cc.y_min = y_centre - half_bar;
  cc.y_max = y_centre + half_bar;
  cc.model = config.containers;
  return cc;
}

ValveBankConfig ValveBankConfigOf(const SortingRunConfig& config) {
  ValveBankConfig v;
  v.nozzle_count = config.nozzle_count;
  v.mode = config.valves.mode;
  v.open_lag = config.valves.open_lag;
  v.close_lag = config.valves.close_lag;
  v.lagged_overlap = config.valves.lagged_overlap;
  return v;
}

bool SortingRunCanFire(const SortingRunConfig& config) {
  if (config.valves.permanently_open || config.detection.misclassification > 0.0) return true;
  for (const SortingMaterial& m : config.materials)
    if (m.reject) return true;
  return false;
}

TrackerConfig TrackerConfigFor(const SortingRunConfig& c, double activation_x, double mean_velocity) {
  DetectionNoise camera;
  camera.position_sigma = c.detection.position_noise;
  TrackerConfig t = DefaultTrackerConfig(camera);
  t.x_detect = c.detection.detect_x;
  t.camera_length = c.detection.camera_length;
  t.x_activation = activation_x;
  t.frame_rate = c.detection.frame_rate;
  t.max_particle_velocity = MaxParticleVelocity(c.geometry.belt_velocity);
  t.measurement_sigma = std::max(kMeasurementSigmaFloor, std::max(c.detection.tracking_measurement_sigma,
                                                                  c.detection.position_noise));
  t.prior_vx = mean_velocity;
  // Process noise for particles on a real belt (issue 18), not the synthetic stream's
  // constant velocities the detection default (0.01 m^2/s^3) suits: in the camera's last
  // decimetre the particles still slip and accelerate toward the belt velocity (mean edge
  // velocity 1.86 m/s at 1.9 m/s belt, 2.21 at 2.9), by friction about mu g ~ 5 m/s^2 along
  // the belt. A white acceleration must cover that over a pass of T ~ 40 ms: q ~ a^2 T ~ 1.
  // With q = 0.01 the filter averaged the velocity over the whole pass and predicted late
  // (time error +0.66 ms mean at 1.9 m/s, +1.9 ms at 2.9). Across the belt the friction damps
  // v_y, so q is ten times smaller there (a larger one costs y accuracy with a noisy camera).
  t.process_noise_along = kBeltProcessNoiseAlong;
  t.process_noise = kBeltProcessNoiseAcross;
  return t;
}

EngineError OptimiseArrangement(const SortingRunConfig& c, const SortingShapes& shapes,
                                const std::vector<double>& per_material_velocity, AdjustmentRow* row) {
  AdjustmentStudyConfig a = c.adjustment;
  a.belt_velocities = {c.geometry.belt_velocity};
  a.work_precision.enabled = false;
  a.nozzle = c.arrangement.nozzle;
  a.reject = c.arrangement.reject;
  a.accept = c.arrangement.accept;
  a.jet = c.jet;
  a.field = c.field;
  a.threads = c.threads;
  a.materials.clear();
  int target = -1;
  for (size_t m = 0; m < c.materials.size(); ++m) {
    if (c.materials[m].reject && target < 0) target = static_cast<int>(m);
  }
  if (target < 0) target = 0;
  const SortingMaterial& material = c.materials[target];
  MaterialSpec spec;
  spec.name = material.name;
  spec.density = material.library.density;
  spec.reject = material.reject;
  // The 2D model's force is 1/2 rho c_D A |u| u with one c_D: it flies each template with
  // c_D = 1 and the extremes over orientations of the 3D drag law's c_D(phi_perp) A_perp at
  // the jet's Reynolds number (PHYSICS.md §6 asks for each mass with its smallest and
  // largest area). With the seed's c_D = 1 times A_perp instead, the pulses were timed for
  // a stronger push than the 3D particles feel (our shapes give c_D ~ 0.7-1.0) and the
  // heaviest fell short of the reject opening.
  double mass_lo = std::numeric_limits<double>::infinity(), mass_hi = 0.0;
  double area_lo = std::numeric_limits<double>::infinity(), area_hi = 0.0;
  std::vector<RepresentativeParticle> physical;
  for (int shape : shapes.shapes_of_material[target]) {
    double lo = 0.0, hi = 0.0;
    EffectiveDragAreas(c, shapes.drag[shape], &lo, &hi);
    physical.push_back({shapes.mass_of_shape[shape], lo, hi});
    mass_lo = std::min(mass_lo, shapes.mass_of_shape[shape]);
    mass_hi = std::max(mass_hi, shapes.mass_of_shape[shape]);
    area_lo = std::min(area_lo, lo);
    area_hi = std::max(area_hi, hi);
  }
  // The envelope: the library's extremes of mass and drag area combined (seed §5.1.1), six
  // masses as the seed's adjustment uses.
  spec.representatives = c.representative_pairing == RepresentativePairing::kEnvelope
                             ? EnvelopeParticles(mass_lo, mass_hi, area_lo, area_hi, spec.mass_count)
                             : std::move(physical);
  spec.particle_velocity_curve = {{c.geometry.belt_velocity, per_material_velocity[target]}};
  a.physics.drag_coefficient = 1.0;
  // Particles ride the belt on their flattest side: the centre of mass half the smallest
  // dimension above it (mean over the templates).
  double height = 0.0;
  for (int shape : shapes.shapes_of_material[target]) height += 0.5 * shapes.drag[shape].smallest_dimension();
  a.start_height = height / static_cast<double>(shapes.shapes_of_material[target].size());
  a.materials.push_back(std::move(spec));
  // The library's particles set the stable step, not the scenario's materials the service
  // saw: never above it.
  a.integration.time_step = std::min(WithDefaultTimeStep(a).integration.time_step, DefaultTimeStep(a));
  AdjustmentStudyResult result;
  if (EngineError e = RunAdjustmentStudy(a, NullObserver(), &result); !e.ok()) return e;
  if (result.rows.empty()) return EngineError::Numerical("the adjustment study returned no row");
  *row = result.rows.front();
  return ValidateArrangement(c, ArrangementFromRow(c, *row), "sorting.optimised_arrangement");
}

SortingArrangement ArrangementFromRow(const SortingRunConfig& c, const AdjustmentRow& row) {
  SortingArrangement a = c.arrangement;
  a.nozzle.x = row.x_n;
  a.nozzle.jet_angle_deg = row.beta_deg;
  a.reject.x = row.x_c;
  a.reject.opening_angle_deg = row.alpha_deg;
  a.accept_x = row.accept_x;
  a.activation_x = row.activation_x;
  a.activation_duration = row.activation_duration;
  return a;
}

}  // namespace sorter::engine::sorting

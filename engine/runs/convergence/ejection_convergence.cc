#include "engine/runs/convergence/ejection_convergence.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "engine/core/format.h"
#include "engine/dem/world/dem_world.h"
#include "engine/fluid/analytic_twin_jet_field.h"
#include "engine/fluid/nozzle_bar.h"
#include "engine/runs/convergence/best_wall_time.h"
#include "engine/runs/convergence/observed_order.h"
#include "engine/sorting/run/jet_drag_forcing.h"
#include "engine/sorting/run/sorting_shapes.h"

namespace sorter::engine::convergence {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct EndState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero(), velocity = Eigen::Vector3d::Zero();
  long long steps = 0;
  long long coupled_steps = 0;  // steps the clump spent in the jet's air
};

// Whole steps to flight_time; refuses a step that does not divide it (the end points of
// two rungs would be at different times).
EngineError StepCount(double flight_time, double dt, long long* n) {
  const double ratio = flight_time / dt;
  *n = std::llround(ratio);
  if (*n < 1 || std::abs(ratio - static_cast<double>(*n)) > 1e-6 * ratio) {
    return EngineError::Invalid(Format("ejection.time_steps: %g s does not divide flight_time %g s", dt, flight_time));
  }
  return EngineError::Ok();
}

class EjectionFlight {
 public:
  explicit EjectionFlight(const EjectionSubject& s) : s_(s), shapes_(sorting::BuildSortingShapes(s.sorting)) {}

  EngineError Prepare() {
    const sorting::SortingRunConfig& c = s_.sorting;
    if (s_.material < 0 || s_.material >= static_cast<int>(shapes_.shapes_of_material.size())) {
      return EngineError::Invalid(Format("ejection.material: index %d, the run has %zu materials", s_.material,
                                         shapes_.shapes_of_material.size()));
    }
    const auto& templates = shapes_.shapes_of_material[s_.material];
    if (s_.template_index < 0 || s_.template_index >= static_cast<int>(templates.size())) {
      return EngineError::Invalid(Format("ejection.template_index: %d, the material has %zu templates",
                                         s_.template_index, templates.size()));
    }
    shape_ = templates[s_.template_index];
    fluid::NozzleBarConfig bar;
    bar.nozzle_count = c.nozzle_count;
    bar.pitch = c.nozzle_pitch;
    bar.y_centre = 0.5 * c.geometry.belt_width;
    bar.outlet_x = c.arrangement.nozzle.x;
    bar.outlet_z = c.arrangement.nozzle.z;
    bar.jet_angle_deg = c.arrangement.nozzle.jet_angle_deg;
    if (EngineError e = fluid::ValidateNozzleBarConfig(bar); !e.ok()) return e;
    std::shared_ptr<const fluid::SingleNozzleField> field = c.field;
    if (!field) field = std::make_shared<fluid::AnalyticTwinJetField>(c.jet);
    bar_ = std::make_unique<fluid::NozzleBar>(bar, std::move(field));
    // Under the centre of the nozzle nearest the belt's centre line: the plane of the 2D
    // model's jet slice, away from the slab faces where the tiled field is cut.
    const int nozzle = std::max(0, bar_->NozzleAt(bar.y_centre));
    const dem::ClumpShape& shape = shapes_.shapes[shape_];
    double reach = 0.0;  // bounding radius about the centre of mass
    for (size_t k = 0; k < shape.radii.size(); ++k) reach = std::max(reach, shape.offsets[k].norm() + shape.radii[k]);
    // At the discharge edge (x = 0), resting on the belt surface (z = 0) with its bounding
    // sphere, moving at the belt velocity.
    start_ = Eigen::Vector3d(0.0, bar_->NozzleCentre(nozzle).y(), reach);
    return EngineError::Ok();
  }

  EngineError Fly(double dt, EndState* out) const {
    long long n = 0;
    if (EngineError e = StepCount(s_.flight_time, dt, &n); !e.ok()) return e;
    const sorting::SortingRunConfig& c = s_.sorting;
    dem::DemModelConfig m;
    m.materials = shapes_.codes;
    m.shapes = shapes_.shapes;
    dem::ApplyDemSettings(c.dem, Eigen::Vector3d(0.0, 0.0, -c.gravity), &m);
    m.time_step = dt;  // no walls, no contacts: the contact-time floor does not apply
    m.min_steps_per_contact = 0.0;
    dem::DemModel model;
    if (EngineError e = dem::DemModel::Build(std::move(m), &model); !e.ok()) return e;
    dem::DemWorld world(model, 1);
    sorting::JetDragForcing drag(shapes_, fluid::AirProperties{c.air_density, c.air_viscosity}, c.drag_area);
    drag.SetBar(bar_.get());
    drag.SetValves(nullptr, true);
    world.AddForcing(&drag);
    if (EngineError e = world.AddClump(shape_, start_, Eigen::Vector3d(c.geometry.belt_velocity, 0.0, 0.0),
                                       Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero());
        !e.ok()) {
      return e;
    }
    for (long long k = 0; k < n; ++k) {
      if (EngineError e = world.Step(); !e.ok()) return e;
    }
    if (world.state().size() != 1) return EngineError::Numerical("ejection: the clump left the world");
    out->position = world.state().position[0];
    out->velocity = world.state().velocity[0];
    out->steps = n;
    out->coupled_steps = drag.coupled_clump_steps();
    return EngineError::Ok();
  }

 private:
  const EjectionSubject& s_;
  sorting::SortingShapes shapes_;
  int shape_ = 0;
  std::unique_ptr<fluid::NozzleBar> bar_;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
};

struct Quantity {
  const char* name;
  const char* unit;
  double (*of)(const EndState&);
};
const Quantity kQuantities[] = {
    {"x_end", "m", [](const EndState& s) { return s.position.x(); }},
    {"z_end", "m", [](const EndState& s) { return s.position.z(); }},
    {"vx_end", "m/s", [](const EndState& s) { return s.velocity.x(); }},
    {"vz_end", "m/s", [](const EndState& s) { return s.velocity.z(); }},
};

}  // namespace

EngineError RunEjectionConvergence(const EjectionSubject& s, int timing_repeats, RunObserver& observer,
                                   ConvergenceResult* out) {
  if (!(s.flight_time > 0.0)) return EngineError::Invalid("ejection.flight_time: must be > 0 s");
  if (s.time_steps.size() < 2) return EngineError::Invalid("ejection.time_steps: at least 2 steps");
  if (!(s.reference_refinement >= 2.0)) return EngineError::Invalid("ejection.reference_refinement: must be >= 2");
  for (double dt : s.time_steps) {  // refuse a bad ladder before the long reference run
    long long n = 0;
    if (EngineError e = StepCount(s.flight_time, dt, &n); !e.ok()) return e;
  }
  EjectionFlight flight(s);
  if (EngineError e = flight.Prepare(); !e.ok()) return e;
  const auto start = std::chrono::steady_clock::now();
  const double finest = *std::min_element(s.time_steps.begin(), s.time_steps.end());
  EndState reference, coarser_reference;
  if (EngineError e = flight.Fly(finest / s.reference_refinement, &reference); !e.ok()) return e;
  // The reference's own error, estimated from a run at twice its step and the formal
  // order: |y(h) - y(2h)| / (2^p - 1).
  if (EngineError e = flight.Fly(2.0 * finest / s.reference_refinement, &coarser_reference); !e.ok()) return e;

  ConvergenceResult r;
  r.subject = "ejection";
  r.reference = Format("the same flight at %g s (the finest step / %g)", finest / s.reference_refinement,
                       s.reference_refinement);
  r.reference_uncertainty = (reference.position - coarser_reference.position).norm() /
                            (std::pow(2.0, kEjectionFormalOrder) - 1.0);
  std::vector<std::vector<ConvergenceRow>> by_quantity(std::size(kQuantities));
  long long coupled = 0;
  for (size_t k = 0; k < s.time_steps.size(); ++k) {
    const double dt = s.time_steps[k];
    RunProgress p;
    p.step_index = static_cast<long long>(k);
    p.step_count = static_cast<long long>(s.time_steps.size());
    p.fraction = static_cast<double>(k) / s.time_steps.size();
    p.detail = Format("ejection dt=%g s", dt);
    p.elapsed_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    observer.OnProgress(p);
    if (observer.ShouldStop()) return EngineError::Cancelled();
    EndState end;
    EngineError error = EngineError::Ok();
    const double wall = BestWallTime(timing_repeats, [&] { error = flight.Fly(dt, &end); });
    if (!error.ok()) return error;
    coupled = std::max(coupled, end.coupled_steps);
    for (size_t q = 0; q < std::size(kQuantities); ++q) {
      ConvergenceRow row;
      row.subject = r.subject;
      row.quantity = kQuantities[q].name;
      row.unit = kQuantities[q].unit;
      row.integrator = "velocity_verlet_drag_relaxation";
      row.time_step = dt;
      row.value = kQuantities[q].of(end);
      row.reference = kQuantities[q].of(reference);
      row.error = std::abs(row.value - row.reference);
      row.wall_time_seconds = wall;
      row.steps = end.steps;
      row.interval_lo = row.interval_hi = kNaN;
      by_quantity[q].push_back(row);
    }
  }
  for (auto& rows : by_quantity) r.rows.insert(r.rows.end(), rows.begin(), rows.end());
  FillSuccessiveOrders(&r.rows);
  const double uncertainty = r.reference_uncertainty;
  const bool in_jet = coupled > 0;
  r.orders = SummariseOrders(r.rows, [&](const ConvergenceRow& row) {
    OrderSpec spec;
    spec.formal_order = in_jet ? kEjectionFormalOrder : 2.0;
    // Positions: the reference's own error; velocities: a relative 1e-12 (round-off).
    spec.floor = std::max(row.unit == std::string("m") ? 2.0 * uncertainty : 0.0, 1e-12 * std::abs(row.reference));
    spec.note = in_jet ? "first order: drag split off the Verlet step (Lie splitting), and the jet's coupling "
                         "region entered between steps"
                       : "the clump never met the jet: gravity only, velocity Verlet";
    return spec;
  });
  r.wall_time_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  *out = std::move(r);
  return EngineError::Ok();
}

}  // namespace sorter::engine::convergence

#include "engine/runs/convergence/collision_convergence.h"

#include <chrono>
#include <cmath>
#include <limits>

#include "engine/core/format.h"
#include "engine/dem/world/dem_world.h"
#include "engine/geometry/plate.h"
#include "engine/runs/convergence/best_wall_time.h"
#include "engine/runs/convergence/observed_order.h"

namespace sorter::engine::convergence {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kParticleCode = "P";
constexpr const char* kPlateCode = "W";

// The gap the spheres close before touching: a fixed distance, so that the contact's onset
// falls at a different phase of a step on each rung (as in a real scene), not always on a
// step boundary.
constexpr double kGapContactTimes = 3.37;  // gap / (v t_c)

struct Measured {
  double cor = 0.0;
  long long steps = 0;
};

EngineError Collide(const CollisionSubject& s, double dt, Measured* out) {
  const bool plate = s.geometry == CollisionGeometry::kSpherePlate;
  dem::DemModelConfig m;
  m.materials = {kParticleCode, kPlateCode};
  m.shapes = {dem::SingleSphere(s.radius, s.density, 0)};
  dem::DemSettings d = s.dem;
  d.pairs = MaterialPairTable();
  d.pairs.Set(kParticleCode, kParticleCode, {s.restitution, 0.0, 0.0});
  d.pairs.Set(kParticleCode, kPlateCode, {s.restitution, 0.0, 0.0});
  dem::ApplyDemSettings(d, Eigen::Vector3d::Zero(), &m);
  m.time_step = dt;
  m.min_steps_per_contact = 1.0;  // the ladder goes deliberately coarse
  const double gap = kGapContactTimes * s.impact_velocity * s.dem.contact_time;
  if (plate) {
    geometry::WallProperties w;
    w.id = {0};
    w.name = "plate";
    w.material = kPlateCode;
    m.walls.plates.push_back(geometry::MakePlate(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(),
                                                 Eigen::Vector3d::UnitY(), 10 * s.radius, 10 * s.radius,
                                                 geometry::PlateSides::kOneSided, w));
  }
  dem::DemModel model;
  if (EngineError e = dem::DemModel::Build(std::move(m), &model); !e.ok()) return e;
  dem::DemWorld world(model, 1);
  // Along z: i comes down onto j (or onto the plate at z = 0, normal +z), closing speed v.
  const double v = s.impact_velocity;
  uint32_t i = 0;
  if (plate) {
    if (EngineError e = world.AddClump(0, Eigen::Vector3d(0, 0, s.radius + gap), Eigen::Vector3d(0, 0, -v),
                                       Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), &i);
        !e.ok())
      return e;
  } else {
    if (EngineError e = world.AddClump(0, Eigen::Vector3d(0, 0, 2 * s.radius + gap), Eigen::Vector3d(0, 0, -0.5 * v),
                                       Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), &i);
        !e.ok())
      return e;
    if (EngineError e = world.AddClump(0, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 0.5 * v),
                                       Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero());
        !e.ok())
      return e;
  }
  // Approach, contact (about t_c) and well apart again: 2 t_c after the nominal end.
  const long long n = std::llround((gap / v + 3.0 * s.dem.contact_time) / dt) + 1;
  for (long long k = 0; k < n; ++k) {
    if (EngineError e = world.Step(); !e.ok()) return e;
  }
  const dem::DemState& st = world.state();
  if (world.contact_count() != 0) return EngineError::Numerical("collision: still in contact at the end of the run");
  const double separation = plate ? st.velocity[0].z() : st.velocity[0].z() - st.velocity[1].z();
  out->cor = separation / v;
  out->steps = n;
  return EngineError::Ok();
}

}  // namespace

EngineError RunCollisionConvergence(const CollisionSubject& s, int timing_repeats, RunObserver& observer,
                                    ConvergenceResult* out) {
  if (s.steps_per_contact.size() < 2) return EngineError::Invalid("collision.steps_per_contact: at least 2 rungs");
  const auto start = std::chrono::steady_clock::now();
  ConvergenceResult r;
  r.subject = "collision";
  r.reference = "the analytic restitution coefficient e of the pair";
  r.reference_uncertainty = 0.0;
  const char* quantity = s.geometry == CollisionGeometry::kSpherePlate ? "cor_sphere_plate" : "cor_sphere_sphere";
  for (size_t k = 0; k < s.steps_per_contact.size(); ++k) {
    const double dt = s.dem.contact_time / s.steps_per_contact[k];
    RunProgress p;
    p.step_index = static_cast<long long>(k);
    p.step_count = static_cast<long long>(s.steps_per_contact.size());
    p.fraction = static_cast<double>(k) / s.steps_per_contact.size();
    p.detail = Format("collision %g steps per contact", s.steps_per_contact[k]);
    p.elapsed_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    observer.OnProgress(p);
    if (observer.ShouldStop()) return EngineError::Cancelled();
    Measured m;
    EngineError error = EngineError::Ok();
    const double wall = BestWallTime(timing_repeats, [&] { error = Collide(s, dt, &m); });
    if (!error.ok()) return error;
    ConvergenceRow row;
    row.subject = r.subject;
    row.quantity = quantity;
    row.unit = "1";
    row.integrator = "velocity_verlet";
    row.time_step = dt;
    row.value = m.cor;
    row.reference = s.restitution;
    row.error = std::abs(m.cor - s.restitution);
    row.wall_time_seconds = wall;
    row.steps = m.steps;
    row.interval_lo = row.interval_hi = kNaN;
    r.rows.push_back(row);
  }
  FillSuccessiveOrders(&r.rows);
  r.orders = SummariseOrders(r.rows, [](const ConvergenceRow&) {
    OrderSpec spec;
    spec.formal_order = 1.0;
    spec.smooth = false;
    spec.floor = 1e-12;
    spec.note = "contact switches on and off between steps: not smooth, the onset phase varies by rung";
    return spec;
  });
  r.wall_time_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  *out = std::move(r);
  return EngineError::Ok();
}

}  // namespace sorter::engine::convergence

#include "engine/dem/world/dem_world.h"

#include <omp.h>

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "engine/dem/contact/tangential_coulomb.h"
#include "engine/dem/motion/rigid_body.h"
#include "engine/core/format.h"

namespace sorter::engine::dem {
namespace {

using Clock = std::chrono::steady_clock;

constexpr uint32_t kMaxClumpId = (1u << 26) - 1;  // keys: 26 bits of clump id, 5 of sphere

// Times one stage into the profile.
class StageTimer {
 public:
  StageTimer(StepProfile* p, Stage s) : p_(p), s_(s), t0_(Clock::now()) {}
  ~StageTimer() { p_->seconds[static_cast<size_t>(s_)] += std::chrono::duration<double>(Clock::now() - t0_).count(); }

 private:
  StepProfile* p_;
  Stage s_;
  Clock::time_point t0_;
};

}  // namespace

const char* StageName(Stage s) {
  switch (s) {
    case Stage::kInsert: return "insert";
    case Stage::kIntegrate1: return "integrate_first_half";
    case Stage::kNeighbours: return "neighbours";
    case Stage::kContacts: return "contacts";
    case Stage::kIntegrate2: return "integrate_second_half";
    case Stage::kForcing: return "forcing";
    case Stage::kRemove: return "remove";
    case Stage::kControl: return "control";
    case Stage::kCount: break;
  }
  return "?";
}

DemWorld::DemWorld(const DemModel& model, int threads)
    : model_(model), threads_(std::max(1, threads)), neighbours_({model.config().skin}) {
  for (const auto& plate : model.config().walls.plates) {
    plate_normal_.push_back(plate.Normal());
    wall_speed_ = std::max(wall_speed_, plate.properties.surface_velocity.norm());
  }
  for (const auto& mesh : model.config().walls.meshes)
    wall_speed_ = std::max(wall_speed_, mesh.properties.surface_velocity.norm());
  const geometry::Aabb& domain = model.config().domain;
  if (!domain.empty()) domain_diagonal_ = (domain.max - domain.min).norm();
  for (const ClumpShape& s : model.config().shapes) {
    double reach = 0.0;
    for (size_t k = 0; k < s.offsets.size(); ++k) reach = std::max(reach, s.offsets[k].norm() + s.radii[k]);
    shape_reach_.push_back(reach);
  }
  for (const ClumpShape& s : model.config().shapes) {
    const Eigen::Vector3d& j = s.principal_moments;
    point_sphere_.push_back(s.offsets.size() == 1 && s.offsets[0] == Eigen::Vector3d::Zero() && j.x() == j.y() &&
                            j.y() == j.z());
  }
  // The fused kernel covers the models it was written against (their names); any other
  // combination takes the sub-model calls.
  const ContactLaw& law = model.law();
  const std::string_view rolling = law.rolling().name();
  fused_ = law.normal().name() == "linear_spring_dashpot" && law.tangential().name() == "coulomb_spring" &&
           (rolling == "none" || rolling == "constant_torque");
  const int m = model.material_count();
  pair_constants_.resize(static_cast<size_t>(m) * m);
  for (int a = 0; a < m; ++a) {
    for (int b = 0; b < m; ++b) {
      const PairCoefficients& c = model.Pair(a, b);
      PairConstants& k = pair_constants_[static_cast<size_t>(a) * m + b];
      k.k_n_per_mass = c.k_n_per_mass;
      k.gamma_n_per_mass = c.gamma_n_per_mass;
      k.k_t_ratio = TangentialStiffnessRatio(c.params.poisson_ratio);
      k.damping_ratio = c.params.tangential_damping_ratio;
      k.mu = c.params.sliding_friction;
      k.mu_r = c.params.rolling_friction;
      // Constant torque with mu_r = 0 gives a zero torque (up to the sign of zero): skip it.
      k.rolling = rolling != "none" && c.params.rolling_friction != 0.0;
    }
  }
  const auto& shapes = model.config().shapes;
  const double h = 0.5 * model.config().time_step;
  for (size_t a = 0; a < shapes.size(); ++a) {
    shape_kick_v_.push_back(h / shapes[a].mass);
    shape_kick_w_.push_back(h / shapes[a].principal_moments.x());
    shape_weight_.push_back(shapes[a].mass * model.config().gravity);
    shape_mass_.push_back(shapes[a].mass);
    shape_inertia_.push_back(model.SmallestMoment(static_cast<int>(a)));
  }
  all_point_ = !shapes.empty() && std::all_of(point_sphere_.begin(), point_sphere_.end(), [](uint8_t p) { return p != 0; });
  for (const geometry::Plate& plate : model.config().walls.plates) {
    const int id = plate.properties.id.value;
    plate_view_.push_back({plate.centre, plate.Normal(), plate.u_axis, plate.v_axis, plate.properties.surface_velocity,
                           plate.half_u, plate.half_v, plate.sides == geometry::PlateSides::kOneSided,
                           static_cast<uint32_t>(id & 0x3ff) << 20});  // WallFeature(id, -1)
  }
  for (size_t a = 0; a < shapes.size(); ++a) {
    for (const geometry::Plate& plate : model.config().walls.plates) {
      // A wall has infinite mass: m* = the sphere's (SphereWallGeometry).
      const PairConstants& pc =
          pair_constants_[static_cast<size_t>(shapes[a].material) * m + model.WallMaterial(plate.properties.id.value)];
      plate_kernel_.push_back(MakePairKernel(shapes[a].mass, pc));
    }
  }
  if (shapes.size() <= 256) {
    shape_kernel_.resize(shapes.size() * shapes.size());
    for (size_t a = 0; a < shapes.size(); ++a) {
      for (size_t b = 0; b < shapes.size(); ++b) {
        shape_kernel_[a * shapes.size() + b] =
            MakePairKernel(EffectiveMass(shapes[a].mass, shapes[b].mass),
                           pair_constants_[static_cast<size_t>(shapes[a].material) * m + shapes[b].material]);
      }
    }
  }
  uniform_ = all_point_ && fused_ && shape_kernel_.size() == 1 && !shape_kernel_[0].rolling;
  kernel_ = uniform_                                        ? StepKernel::kUniform
            : fused_ && all_point_ && !shape_kernel_.empty() ? StepKernel::kPointSpheres
            : fused_                                         ? StepKernel::kFusedClumps
                                                             : StepKernel::kSubModels;
}

const char* StepKernelName(StepKernel k) {
  switch (k) {
    case StepKernel::kSubModels: return "sub_models";
    case StepKernel::kFusedClumps: return "fused_clumps";
    case StepKernel::kPointSpheres: return "point_spheres";
    case StepKernel::kUniform: return "uniform";
  }
  return "unknown";
}

void DemWorld::SetThreads(int threads) {
  threads_ = std::max(1, threads);
  partition_valid_ = false;
}

void DemWorld::SelectStepThreads() {
  const size_t spheres = sphere_owner_.size();
  const size_t per_thread = all_point_ ? kSpheresPerThread : kClumpSpheresPerThread;
  const int t = static_cast<int>(std::min<size_t>(threads_, std::max<size_t>(1, spheres / per_thread)));
  if (t == step_threads_) return;
  step_threads_ = t;
  neighbours_.set_threads(t);
  partition_valid_ = false;
}

EngineError DemWorld::AddClump(int shape, const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                               const Eigen::Quaterniond& orientation, const Eigen::Vector3d& body_rate, uint32_t* id) {
  const auto& shapes = model_.config().shapes;
  if (shape < 0 || shape >= static_cast<int>(shapes.size())) return EngineError::Invalid("clump shape: no such shape");
  if (next_id_ > kMaxClumpId) return EngineError::Invalid("clumps: more than 2^26 inserted in one run");
  if (!position.allFinite() || !velocity.allFinite() || !body_rate.allFinite())
    return EngineError::Invalid("clump: position and velocities must be finite");
  const geometry::Aabb& domain = model_.config().domain;
  if (!domain.empty() && !domain.Contains(position))
    return EngineError::Invalid(Format("clump at (%.4g, %.4g, %.4g) m: outside the domain", position.x(), position.y(),
                                       position.z()));
  const ClumpShape& s = shapes[shape];
  const Eigen::Quaterniond q = orientation.normalized();
  // Explicit particles must start apart: an initial overlap would fire them apart with
  // energy nobody put in. O(spheres) per call; Append keeps the centres current, so
  // building a bed clump by clump does not recompute them every time.
  UpdateSpheres(/*sides=*/false);
  for (size_t k = 0; k < s.offsets.size(); ++k) {
    const Eigen::Vector3d c = position + q * s.offsets[k];
    for (size_t o = 0; o < sphere_centre_.size(); ++o) {
      const Eigen::Vector3d d = sphere_centre_[o] - c;
      const double reach = sphere_radius_[o] + s.radii[k];
      if (std::abs(d.x()) >= reach) continue;  // |d| >= |d_x| holds in floating point too
      if (d.norm() < reach) {
        return EngineError::Invalid(Format("clump at (%.4g, %.4g, %.4g) m overlaps clump %u", position.x(),
                                           position.y(), position.z(), state_.id[sphere_owner_[o]]));
      }
    }
    geometry::WallContact contact;
    for (const auto& plate : model_.config().walls.plates) {
      if (geometry::SpherePlateContact(c, s.radii[k], plate, &contact)) {
        return EngineError::Invalid(Format("clump at (%.4g, %.4g, %.4g) m overlaps wall '%s'", position.x(),
                                           position.y(), position.z(), plate.properties.name.c_str()));
      }
    }
  }
  const uint32_t new_id = Append({shape, position, velocity, q, body_rate});
  if (id) *id = new_id;
  return EngineError::Ok();
}

uint32_t DemWorld::Append(const NewClump& clump) {
  const uint32_t new_id = next_id_++;
  const ClumpShape& shape = model_.config().shapes[clump.shape];
  added_speed_ = std::max(added_speed_, clump.velocity.norm() + clump.body_rate.norm() * shape_reach_[clump.shape]);
  energy_baseline_valid_ = false;
  state_.id.push_back(new_id);
  ahead_valid_ = false;
  clump_rank_.push_back(new_id);  // above every rank (they stay below next_id_)
  state_.shape.push_back(clump.shape);
  state_.position.push_back(clump.position);
  state_.velocity.push_back(clump.velocity);
  if (point_sphere_[clump.shape]) {
    // A point sphere's body frame is kept the world frame (Integrate): exact, since its
    // inertia is isotropic and its orientation moves no sphere.
    const Eigen::Quaterniond q = clump.orientation.normalized();
    state_.orientation.push_back(Eigen::Quaterniond::Identity());
    state_.body_rate.push_back(q * clump.body_rate);
  } else {
    state_.orientation.push_back(clump.orientation.normalized());
    state_.body_rate.push_back(clump.body_rate);
  }
  state_.force.push_back(shape.mass * model_.config().gravity);
  state_.torque.push_back(Eigen::Vector3d::Zero());
  neighbours_.Invalidate();
  if (layout_valid_ && centres_valid_) {
    // Extend the sphere arrays in place (the new clump is last, its keys the largest).
    const size_t c = state_.size() - 1;
    for (size_t k = 0; k < shape.offsets.size(); ++k) {
      sphere_owner_.push_back(static_cast<uint32_t>(c));
      sphere_key_.push_back((static_cast<uint64_t>(new_id) << 5) | k);
      sphere_radius_.push_back(shape.radii[k]);
      sphere_material_.push_back(static_cast<uint16_t>(shape.material));
      sphere_centre_.push_back(state_.position[c] + state_.orientation[c] * shape.offsets[k]);
    }
    clump_sphere_.push_back(static_cast<uint32_t>(sphere_owner_.size()));
  } else {
    layout_valid_ = false;
  }
  return new_id;
}

EngineError DemWorld::InsertStage() {
  const auto& shapes = model_.config().shapes;
  const geometry::Aabb& domain = model_.config().domain;
  for (ClumpSource* source : sources_) {
    emitted_.clear();
    source->Emit(state_, &emitted_);
    for (const NewClump& c : emitted_) {
      if (c.shape < 0 || c.shape >= static_cast<int>(shapes.size())) return EngineError::Invalid("inserted clump: no such shape");
      if (next_id_ > kMaxClumpId) return EngineError::Invalid("clumps: more than 2^26 inserted in one run");
      if (!c.position.allFinite() || !c.velocity.allFinite() || !c.body_rate.allFinite())
        return EngineError::Invalid("inserted clump: position and velocities must be finite");
      if (!domain.empty() && !domain.Contains(c.position))
        return EngineError::Invalid(Format("inserted clump at (%.4g, %.4g, %.4g) m: outside the domain", c.position.x(),
                                           c.position.y(), c.position.z()));
      Append(c);
    }
  }
  return EngineError::Ok();
}

void DemWorld::UpdateSphereLayout() {
  const auto& shapes = model_.config().shapes;
  const size_t clumps = state_.size();
  clump_sphere_.resize(clumps + 1);
  clump_sphere_[0] = 0;
  for (size_t c = 0; c < clumps; ++c) {
    clump_sphere_[c + 1] = clump_sphere_[c] + static_cast<uint32_t>(shapes[state_.shape[c]].offsets.size());
  }
  const size_t n = clump_sphere_[clumps];
  sphere_owner_.resize(n);
  sphere_key_.resize(n);
  sphere_radius_.resize(n);
  sphere_material_.resize(n);
  for (size_t c = 0; c < clumps; ++c) {
    const ClumpShape& s = shapes[state_.shape[c]];
    for (size_t k = 0; k < s.offsets.size(); ++k) {
      const size_t sp = clump_sphere_[c] + k;
      sphere_owner_[sp] = static_cast<uint32_t>(c);
      sphere_key_[sp] = (static_cast<uint64_t>(clump_rank_[c]) << 5) | k;
      sphere_radius_[sp] = s.radii[k];
      sphere_material_[sp] = static_cast<uint16_t>(s.material);
      // Ranks grow with the index (Append, Compact and the spatial sort keep it so): the
      // history merges rely on it.
      assert(sp == 0 || sphere_key_[sp - 1] < sphere_key_[sp]);
    }
  }
  layout_valid_ = true;
  centres_valid_ = false;
}

bool DemWorld::UpdateSpheres(bool sides) {
  if (!layout_valid_) UpdateSphereLayout();
  if (centres_valid_ && !sides) return true;
  const auto& shapes = model_.config().shapes;
  const size_t n = sphere_owner_.size();
  sphere_centre_.resize(n);
  if (sides) {
    sphere_hot_.resize(n);
    sphere_kin_.resize(n);
  }
  const long long clumps = static_cast<long long>(state_.size());
  // With sides (the neighbour stage), the Verlet list's displacement check in the same pass.
  const bool check = sides && neighbours_.CanCheck(n);
  bool moved = !check;
#pragma omp parallel for num_threads(step_threads_) schedule(static) if (step_threads_ > 1) reduction(|| : moved)
  for (long long c = 0; c < clumps; ++c) {
    const int shape = state_.shape[c];
    const Eigen::Vector3d& x = state_.position[c];
    if (point_sphere_[shape]) {
      // One sphere at the centre of mass: centre = com = x, omega = body_rate (the world rate).
      const size_t sp = clump_sphere_[c];
      sphere_centre_[sp] = x;
      if (!sides) continue;
      if (check && !moved) moved = neighbours_.MovedTooFar(sp, x);
      sphere_hot_[sp] = {x, sphere_radius_[sp]};
      SphereKin& kin = sphere_kin_[sp];
      kin.velocity = state_.velocity[c];
      kin.omega = state_.body_rate[c];
      kin.com = x;
      kin.owner = static_cast<uint32_t>(c);
      kin.shape = static_cast<uint32_t>(shape);
      continue;
    }
    const ClumpShape& s = shapes[shape];
    const Eigen::Quaterniond& q = state_.orientation[c];
    const Eigen::Vector3d omega = !sides                         ? Eigen::Vector3d::Zero()
                                  : point_sphere_[state_.shape[c]] ? state_.body_rate[c]
                                                                   : Eigen::Vector3d(q * state_.body_rate[c]);
    for (size_t k = 0; k < s.offsets.size(); ++k) {
      const size_t sp = clump_sphere_[c] + k;
      // A sphere at the centre of mass (every single sphere) needs no rotation: x + q 0 = x
      // (up to the sign of a zero coordinate).
      const Eigen::Vector3d& o = s.offsets[k];
      sphere_centre_[sp] = (o.x() == 0.0 && o.y() == 0.0 && o.z() == 0.0) ? x : Eigen::Vector3d(x + q * o);
      if (!sides) continue;
      if (check && !moved) moved = neighbours_.MovedTooFar(sp, sphere_centre_[sp]);
      SphereHot& hot = sphere_hot_[sp];
      hot.centre = sphere_centre_[sp];
      hot.radius = s.radii[k];
      SphereKin& kin = sphere_kin_[sp];
      kin.velocity = state_.velocity[c];
      kin.omega = omega;
      kin.com = x;
      kin.owner = static_cast<uint32_t>(c);
      kin.shape = static_cast<uint32_t>(state_.shape[c]);
    }
  }
  centres_valid_ = true;
  return moved;
}

EngineError DemWorld::Step() {
  {
    StageTimer t(&profile_, Stage::kInsert);
    if (!energy_baseline_valid_) ResetEnergyBaseline();
    if (EngineError e = InsertStage(); !e.ok()) return e;
    if (!layout_valid_) UpdateSphereLayout();
    SelectStepThreads();
  }
  if (UniformStepReady()) {
    // The uniform path on several threads: the first half kick, the contacts and the second
    // half kick in one parallel region, timed as the contact stage.
    StageTimer t(&profile_, Stage::kContacts);
    UniformStep();
  } else {
    { StageTimer t(&profile_, Stage::kIntegrate1); IntegrateFirstHalf(); }
    { StageTimer t(&profile_, Stage::kNeighbours); NeighbourStage(); }
    { StageTimer t(&profile_, Stage::kContacts); ContactStage(); }
  }
  { StageTimer t(&profile_, Stage::kIntegrate2); IntegrateSecondHalf(); }
  if (!forcings_.empty()) {
    StageTimer t(&profile_, Stage::kForcing);
    for (ClumpForcing* f : forcings_) f->Apply(state_.time, model_.config().time_step, &state_);
  }
  const size_t spheres = sphere_radius_.size();
  EngineError e;
  { StageTimer t(&profile_, Stage::kRemove); e = RemoveStage(); }
  const double t_prev = state_.time;
  state_.time += model_.config().time_step;
  ++state_.step;
  ++profile_.steps;
  profile_.sphere_steps += static_cast<long long>(spheres);
  profile_.contacts += static_cast<long long>(contact_count_);
  profile_.peak_spheres = std::max(profile_.peak_spheres, static_cast<long long>(spheres));
  profile_.peak_clumps = std::max(profile_.peak_clumps, static_cast<long long>(state_.size()));
  if (e.ok() && state_.step % kGuardInterval == 0) {
    StageTimer t(&profile_, Stage::kRemove);
    e = GuardStage();
  }
  if (e.ok() && !controls_.empty()) {
    StageTimer t(&profile_, Stage::kControl);
    for (StepControl* c : controls_) {
      if (e = c->Control(t_prev, state_.time, this); !e.ok()) break;
    }
  }
  return e;
}

double DemWorld::SpeedBound() const {
  const DemModelConfig& cfg = model_.config();
  if (cfg.max_speed > 0.0) return cfg.max_speed;
  double v = std::max({1.0, wall_speed_, added_speed_});
  for (const ClumpForcing* f : forcings_) v = std::max(v, f->MaxSpeed());
  const double g = cfg.gravity.norm();
  // The largest fall inside the domain; without one, free fall for the time run so far.
  v = domain_diagonal_ > 0.0 ? std::max(v, std::sqrt(2.0 * g * domain_diagonal_)) : v + g * state_.time;
  return kSpeedBoundFactor * v;
}

void DemWorld::ResetEnergyBaseline() {
  energy_baseline_valid_ = true;
  if (!sources_.empty() || !forcings_.empty() || wall_speed_ > 0.0) return;  // not closed: no energy check
  const auto& cfg = model_.config();
  double length = domain_diagonal_;
  if (length == 0.0) {
    geometry::Aabb extent;
    for (const Eigen::Vector3d& x : state_.position) extent.Extend(x);
    if (!extent.empty()) length = (extent.max - extent.min).norm();
  }
  double mass = 0.0;
  for (int shape : state_.shape) mass += cfg.shapes[shape].mass;
  const double kinetic = KineticEnergy();
  energy_baseline_ = kinetic + PotentialEnergy();
  energy_tolerance_ = kEnergyTolerance * (kinetic + mass * (cfg.gravity.norm() * length + 0.5));
}

EngineError DemWorld::GuardStage() {
  const DemModelConfig& cfg = model_.config();
  const double bound = SpeedBound();
  double fastest = 0.0;
  size_t who = 0;
  bool spin = false;
  for (size_t c = 0; c < state_.size(); ++c) {
    const double v = state_.velocity[c].norm(), w = state_.body_rate[c].norm() * shape_reach_[state_.shape[c]];
    if (v > fastest) fastest = v, who = c, spin = false;
    if (w > fastest) fastest = w, who = c, spin = true;
  }
  const std::string cause = Format(
      "likely cause: the step (%.3g s, %.1f steps per %.3g s contact) is too large for the contact stiffness, "
      "or clumps started overlapping or too fast",
      cfg.time_step, cfg.contact_time / cfg.time_step, cfg.contact_time);
  if (fastest > bound) {
    return EngineError::Numerical(Format("t = %.6f s: clump %u %s %.4g m/s, above the run-time bound of %.4g m/s; %s",
                                         state_.time, state_.id[who], spin ? "spins at a surface speed of" : "moves at",
                                         fastest, bound, cause.c_str()));
  }
  const bool closed = sources_.empty() && forcings_.empty() && wall_speed_ == 0.0;
  if (!closed || !energy_baseline_valid_ || state_.size() == 0) return EngineError::Ok();
  const double energy = KineticEnergy() + PotentialEnergy();
  if (energy > energy_baseline_ + energy_tolerance_) {
    return EngineError::Numerical(Format(
        "t = %.6f s: the mechanical energy of a closed scene (no source, forcing or moving wall) rose from %.6g J "
        "to %.6g J, more than the tolerance of %.3g J; clump %u is the fastest at %.4g m/s; %s",
        state_.time, energy_baseline_, energy, energy_tolerance_, state_.id[who], fastest, cause.c_str()));
  }
  return EngineError::Ok();
}

void DemWorld::IntegrateFirstHalf() {
  if (uniform_) {
    IntegrateUniform();
  } else if (all_point_) {
    IntegratePoints();
  } else {
    Integrate(/*drift=*/true);
  }
}

void DemWorld::IntegratePoints() {
  const double dt = model_.config().time_step;
  const long long n = static_cast<long long>(state_.size());
  // Point spheres: sphere c is clump c (all_point_), so the contact view is written here,
  // in the pass that moves the clumps, and the neighbour stage has nothing left to copy.
  sphere_hot_.resize(n);
  sphere_kin_.resize(n);
  const bool check_moved = neighbours_.CanCheck(static_cast<size_t>(n));
  bool moved = !check_moved;
  Eigen::Vector3d* position = state_.position.data();
  Eigen::Vector3d* velocity = state_.velocity.data();
  Eigen::Vector3d* rate = state_.body_rate.data();
  const Eigen::Vector3d* force = state_.force.data();
  const Eigen::Vector3d* torque = state_.torque.data();
  const int* shape = state_.shape.data();
  SphereHot* hot = sphere_hot_.data();
  SphereKin* kin = sphere_kin_.data();
  const double* radius = sphere_radius_.data();
#pragma omp parallel for num_threads(step_threads_) schedule(static) if (step_threads_ > 1) reduction(|| : moved)
  for (long long c = 0; c < n; ++c) {
    const int sh = shape[c];
    // The expressions of Integrate's point-sphere branch (the same bits).
    velocity[c] += shape_kick_v_[sh] * force[c];
    rate[c] += shape_kick_w_[sh] * torque[c];
    position[c] += dt * velocity[c];
    const Eigen::Vector3d x = position[c];
    if (check_moved && !moved) moved = neighbours_.MovedTooFar(static_cast<size_t>(c), x);
    hot[c].centre = x;
    hot[c].radius = radius[c];
    SphereKin& k = kin[c];
    k.velocity = velocity[c];
    k.omega = rate[c];
    k.com = x;
    k.owner = static_cast<uint32_t>(c);
    k.shape = static_cast<uint32_t>(sh);
  }
  centres_valid_ = false;
  point_moved_ = moved;
}

void DemWorld::Integrate(bool drift) {
  const double dt = model_.config().time_step;
  const auto& shapes = model_.config().shapes;
  const long long n = static_cast<long long>(state_.size());
  // The second half kick also does the remove stage's checks on the state it leaves (the
  // same tests on the same values, one pass less).
  const geometry::Aabb& domain = model_.config().domain;
  const bool check = !drift;
  long long first_bad = n;
  bool outside = false;
  // 0: fine, 1: non-finite, 2: outside the domain. (A lambda capturing the reduction
  // variables would see the shared ones, not the threads' copies.)
  auto check_clump = [this, &domain](long long c) {
    if (!state_.position[c].allFinite() || !state_.velocity[c].allFinite() || !state_.body_rate[c].allFinite() ||
        !state_.force[c].allFinite()) {
      return 1;
    }
    return !domain.empty() && !domain.Contains(state_.position[c]) ? 2 : 0;
  };
#pragma omp parallel for num_threads(step_threads_) schedule(static) if (step_threads_ > 1) reduction(min : first_bad) \
    reduction(|| : outside)
  for (long long c = 0; c < n; ++c) {
    const int shape = state_.shape[c];
    if (point_sphere_[shape]) {
      // One sphere at the centre of mass, isotropic inertia: J dw/dt = T in any frame and
      // the orientation (kept the identity, Append) touches no force. No quaternion work.
      // (h / mass and h / J come precomputed by shape, the same expressions.)
      state_.velocity[c] += shape_kick_v_[shape] * state_.force[c];
      state_.body_rate[c] += shape_kick_w_[shape] * state_.torque[c];
      if (drift) state_.position[c] += dt * state_.velocity[c];
      if (check) {
        const int r = check_clump(c);
        if (r == 1) first_bad = std::min(first_bad, c);
        if (r == 2) outside = true;
      }
      continue;
    }
    const ClumpShape& s = shapes[shape];
    RigidBodyState b{state_.position[c], state_.velocity[c], state_.orientation[c], state_.body_rate[c]};
    KickHalf({s.mass, s.principal_moments}, state_.force[c], state_.torque[c], dt, &b);
    if (drift) {
      Drift(dt, &b);
      state_.position[c] = b.position;
      state_.orientation[c] = b.orientation;
    }
    state_.velocity[c] = b.velocity;
    state_.body_rate[c] = b.body_rate;
    if (check) {
      const int r = check_clump(c);
      if (r == 1) first_bad = std::min(first_bad, c);
      if (r == 2) outside = true;
    }
  }
  if (drift) centres_valid_ = false;
  if (check) {
    first_bad_ = first_bad;
    outside_ = outside;
  }
}

void DemWorld::NeighbourStage() {
  if (all_point_) {
    // The contact view and the displacement check came with the first half kick; the
    // centres array the list builds from is needed only for a rebuild.
    const bool moved = point_moved_ || !neighbours_.CanCheck(sphere_owner_.size());
    // The list is rebuilt anyway: the moment to restore a spatial order of the clumps.
    if (moved && uniform_) SortClumpsSpatially();
    if (moved) UpdateSpheres(/*sides=*/false);
    const bool rebuilt = neighbours_.Update(sphere_centre_, sphere_radius_, sphere_owner_, moved);
    if (rebuilt) TransferPairHistory();
    if (rebuilt || plate_near_.size() != sphere_radius_.size()) UpdatePlateNear();
    if (!partition_valid_) PartitionSpheres();
    return;
  }
  const bool moved = UpdateSpheres(/*sides=*/true);
  const bool rebuilt = neighbours_.Update(sphere_centre_, sphere_radius_, sphere_owner_, moved);
  if (rebuilt) TransferPairHistory();
  if (rebuilt || plate_near_.size() != sphere_radius_.size()) UpdatePlateNear();
  if (!partition_valid_) PartitionSpheres();
}

void DemWorld::UpdatePlateNear() {
  UpdatePlateMasks();
  const bool meshes = !model_.config().walls.meshes.empty();
  wall_spheres_.clear();
  for (size_t s = 0; s < plate_near_.size(); ++s) {
    if (meshes || plate_near_[s] != 0) wall_spheres_.push_back(static_cast<uint32_t>(s));
  }
}

void DemWorld::UpdatePlateMasks() {
  const std::vector<Eigen::Vector3d>& reference = neighbours_.reference();  // the centres at the build
  const size_t n = sphere_radius_.size();
  plate_near_.assign(n, 0);
  if (plate_view_.empty()) return;
  if (plate_view_.size() > 32 || reference.size() != n) {
    plate_near_.assign(n, ~0u);
    return;
  }
  // Until the next build no centre moves more than skin / 2 from its reference: a plane
  // farther than r + skin (a margin of skin / 2 over the bound) cannot be touched.
  const double margin = neighbours_.skin();
  const long long count = static_cast<long long>(n);
#pragma omp parallel for num_threads(step_threads_) schedule(static) if (step_threads_ > 1)
  for (long long s = 0; s < count; ++s) {
    uint32_t mask = 0;
    for (size_t w = 0; w < plate_view_.size(); ++w) {
      const PlateView& pv = plate_view_[w];
      if (std::abs((reference[s] - pv.centre).dot(pv.normal)) < sphere_radius_[s] + margin) mask |= 1u << w;
    }
    plate_near_[s] = mask;
  }
}

void DemWorld::IntegrateSecondHalf() {
  if (all_point_) {
    // Done by the contact stage, clump by clump once its force is complete (KickPoint):
    // the forces are still in cache and a parallel region less per step.
  } else {
    Integrate(/*drift=*/false);
  }
}

EngineError DemWorld::RemoveStage() {
  const geometry::Aabb& domain = model_.config().domain;
  const long long n = static_cast<long long>(state_.size());
  // first_bad_ and outside_ come from the second half kick (Integrate) of this step.
  const long long first_bad = first_bad_;
  const bool outside = outside_;
  if (first_bad < n) {
    const size_t c = static_cast<size_t>(first_bad);
    return EngineError::Numerical(Format(
        "t = %.6f s: clump %u has a non-finite %s; the step (%.3g s) is too large for a contact or a force "
        "diverged",
        state_.time, state_.id[c], state_.position[c].allFinite() ? "velocity or force" : "position",
        model_.config().time_step));
  }
  if (!outside) return EngineError::Ok();
  Compact([&](size_t c) {
    if (domain.Contains(state_.position[c])) return true;
    removed_.push_back({state_.id[c], state_.time, state_.position[c], state_.velocity[c]});
    return false;
  });
  return EngineError::Ok();
}

void DemWorld::RemoveSource(ClumpSource* source) {
  sources_.erase(std::remove(sources_.begin(), sources_.end(), source), sources_.end());
  neighbours_.Invalidate();
  energy_baseline_valid_ = false;  // the scene may be closed now: its energy is watched from here
}

size_t DemWorld::RemoveClumps(const std::vector<uint32_t>& ids) {
  if (ids.empty()) return 0;
  std::vector<uint32_t> sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  const size_t before = state_.size();
  Compact([&](size_t c) { return !std::binary_search(sorted.begin(), sorted.end(), state_.id[c]); });
  if (state_.size() != before) energy_baseline_valid_ = false;
  return before - state_.size();
}

template <typename Keep>
void DemWorld::Compact(Keep keep_clump) {
  ahead_valid_ = false;
  size_t keep = 0;
  for (size_t c = 0; c < state_.size(); ++c) {
    if (!keep_clump(c)) continue;
    if (keep != c) {
      state_.id[keep] = state_.id[c];
      clump_rank_[keep] = clump_rank_[c];
      state_.shape[keep] = state_.shape[c];
      state_.position[keep] = state_.position[c];
      state_.velocity[keep] = state_.velocity[c];
      state_.orientation[keep] = state_.orientation[c];
      state_.body_rate[keep] = state_.body_rate[c];
      state_.force[keep] = state_.force[c];
      state_.torque[keep] = state_.torque[c];
    }
    ++keep;
  }
  if (keep == state_.size()) return;
  for (auto* v : {&state_.position, &state_.velocity, &state_.body_rate, &state_.force, &state_.torque}) v->resize(keep);
  state_.id.resize(keep);
  clump_rank_.resize(keep);
  state_.shape.resize(keep);
  state_.orientation.resize(keep);
  neighbours_.Invalidate();
  layout_valid_ = false;
}

double DemWorld::KineticEnergy() const {
  double e = 0.0;
  const auto& shapes = model_.config().shapes;
  for (size_t c = 0; c < state_.size(); ++c) {
    const ClumpShape& s = shapes[state_.shape[c]];
    e += 0.5 * s.mass * state_.velocity[c].squaredNorm() +
         0.5 * state_.body_rate[c].dot(s.principal_moments.cwiseProduct(state_.body_rate[c]));
  }
  return e;
}

double DemWorld::PotentialEnergy() const {
  double e = 0.0;
  const auto& cfg = model_.config();
  for (size_t c = 0; c < state_.size(); ++c) e -= cfg.shapes[state_.shape[c]].mass * cfg.gravity.dot(state_.position[c]);
  return e;
}

}  // namespace sorter::engine::dem

#include "engine/dem/world/dem_world.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "engine/dem/motion/rigid_body.h"
#include "engine/geometry/sphere_wall_contact.h"

namespace sorter::engine::dem {
namespace {

using Clock = std::chrono::steady_clock;

constexpr uint64_t kWallBit = 0x80000000ull;
constexpr uint32_t kMaxClumpId = (1u << 26) - 1;  // leaves the top bit of a key for walls

uint64_t PairKey(uint64_t a, uint64_t b) { return a < b ? (a << 32) | b : (b << 32) | a; }
uint64_t WallKey(uint64_t sphere, int wall, int triangle) {
  return (sphere << 32) | kWallBit | (static_cast<uint64_t>(wall & 0x3ff) << 20) | (static_cast<uint64_t>(triangle + 1) & 0xfffff);
}

std::string Format(const char* fmt, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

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
    case Stage::kRemove: return "remove";
    case Stage::kCount: break;
  }
  return "?";
}

DemWorld::DemWorld(const DemModel& model, int threads)
    : model_(model), neighbours_({model.config().skin}), threads_(std::max(1, threads)) {
  for (const auto& plate : model.config().walls.plates) plate_normal_.push_back(plate.Normal());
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
  // energy nobody put in.
  UpdateSpheres();
  for (size_t k = 0; k < s.offsets.size(); ++k) {
    const Eigen::Vector3d c = position + q * s.offsets[k];
    for (size_t o = 0; o < sphere_centre_.size(); ++o) {
      if ((sphere_centre_[o] - c).norm() < sphere_radius_[o] + s.radii[k]) {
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
  state_.id.push_back(new_id);
  state_.shape.push_back(clump.shape);
  state_.position.push_back(clump.position);
  state_.velocity.push_back(clump.velocity);
  state_.orientation.push_back(clump.orientation.normalized());
  state_.body_rate.push_back(clump.body_rate);
  state_.force.push_back(model_.config().shapes[clump.shape].mass * model_.config().gravity);
  state_.torque.push_back(Eigen::Vector3d::Zero());
  neighbours_.Invalidate();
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

void DemWorld::UpdateSpheres() {
  sphere_centre_.clear();
  sphere_radius_.clear();
  sphere_owner_.clear();
  sphere_key_.clear();
  const auto& shapes = model_.config().shapes;
  for (size_t c = 0; c < state_.size(); ++c) {
    const ClumpShape& s = shapes[state_.shape[c]];
    for (size_t k = 0; k < s.offsets.size(); ++k) {
      sphere_centre_.push_back(state_.position[c] + state_.orientation[c] * s.offsets[k]);
      sphere_radius_.push_back(s.radii[k]);
      sphere_owner_.push_back(static_cast<uint32_t>(c));
      sphere_key_.push_back((static_cast<uint64_t>(state_.id[c]) << 5) | k);
    }
  }
}

EngineError DemWorld::Step() {
  {
    StageTimer t(&profile_, Stage::kInsert);
    if (EngineError e = InsertStage(); !e.ok()) return e;
  }
  { StageTimer t(&profile_, Stage::kIntegrate1); IntegrateFirstHalf(); }
  { StageTimer t(&profile_, Stage::kNeighbours); NeighbourStage(); }
  { StageTimer t(&profile_, Stage::kContacts); ContactStage(); }
  { StageTimer t(&profile_, Stage::kIntegrate2); IntegrateSecondHalf(); }
  EngineError e;
  { StageTimer t(&profile_, Stage::kRemove); e = RemoveStage(); }
  state_.time += model_.config().time_step;
  ++state_.step;
  ++profile_.steps;
  profile_.sphere_steps += static_cast<long long>(sphere_centre_.size());
  profile_.contacts += static_cast<long long>(history_.size());
  return e;
}

void DemWorld::IntegrateFirstHalf() { Integrate(/*drift=*/true); }

void DemWorld::Integrate(bool drift) {
  const double dt = model_.config().time_step;
  const auto& shapes = model_.config().shapes;
  const long long n = static_cast<long long>(state_.size());
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (long long c = 0; c < n; ++c) {
    const ClumpShape& s = shapes[state_.shape[c]];
    RigidBodyState b{state_.position[c], state_.velocity[c], state_.orientation[c], state_.body_rate[c]};
    KickHalf({s.mass, s.principal_moments}, state_.force[c], state_.torque[c], dt, &b);
    if (drift) {
      Drift(dt, &b);
      state_.position[c] = b.position;
      state_.orientation[c] = b.orientation;
    }
    state_.velocity[c] = b.velocity;
    state_.body_rate[c] = b.body_rate;
  }
}

void DemWorld::NeighbourStage() {
  UpdateSpheres();
  neighbours_.Update(sphere_centre_, sphere_radius_, sphere_owner_);
  UpdateSides();
}

void DemWorld::UpdateSides() {
  // Every sphere takes part in several contacts per step: build its contact view once.
  std::vector<Eigen::Vector3d> omega(state_.size());
  for (size_t c = 0; c < state_.size(); ++c) omega[c] = state_.orientation[c] * state_.body_rate[c];
  sphere_side_.resize(sphere_centre_.size());
  const auto& shapes = model_.config().shapes;
  const long long n = static_cast<long long>(sphere_centre_.size());
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (long long s = 0; s < n; ++s) {
    const uint32_t c = sphere_owner_[s];
    ContactSide& side = sphere_side_[s];
    side.centre = sphere_centre_[s];
    side.radius = sphere_radius_[s];
    side.com = state_.position[c];
    side.velocity = state_.velocity[c];
    side.omega = omega[c];
    side.mass = shapes[state_.shape[c]].mass;
    side.inertia = model_.SmallestMoment(state_.shape[c]);
  }
}

void DemWorld::ContactStage() {
  const DemModelConfig& cfg = model_.config();
  const double dt = cfg.time_step;
  const ContactLaw& law = model_.law();
  const size_t clumps = state_.size();
  const std::vector<SpherePair>& pairs = neighbours_.pairs();
  const int threads = threads_;
  thread_force_.assign(static_cast<size_t>(threads) * clumps, Eigen::Vector3d::Zero());
  thread_torque_.assign(static_cast<size_t>(threads) * clumps, Eigen::Vector3d::Zero());
  pair_state_.resize(pairs.size());
  pair_active_.assign(pairs.size(), 0);
  thread_wall_history_.resize(threads);
  auto material_of = [&](uint32_t sphere) { return cfg.shapes[state_.shape[sphere_owner_[sphere]]].material; };

#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    Eigen::Vector3d* force = &thread_force_[static_cast<size_t>(t) * clumps];
    Eigen::Vector3d* torque = &thread_torque_[static_cast<size_t>(t) * clumps];

    // Sphere-sphere: static partition of the (deterministically ordered) pair list.
#pragma omp for schedule(static)
    for (size_t k = 0; k < pairs.size(); ++k) {
      const SpherePair& p = pairs[k];
      const ContactSide& i = sphere_side_[p.i];
      const ContactSide& j = sphere_side_[p.j];
      const auto it = history_.find(PairKey(sphere_key_[p.i], sphere_key_[p.j]));
      ContactState st = it == history_.end() ? ContactState{} : it->second;
      const auto f = law.ComputeSphereSphere(i, j, dt, model_.Pair(material_of(p.i), material_of(p.j)), &st);
      if (!f) continue;  // apart: the contact ends and its history with it
      const uint32_t ci = sphere_owner_[p.i], cj = sphere_owner_[p.j];
      force[ci] += f->force_i;
      torque[ci] += f->torque_i;
      force[cj] += f->force_j;
      torque[cj] += f->torque_j;
      pair_state_[k] = st;
      pair_active_[k] = 1;
    }

    // Sphere-wall: every sphere against every wall.
    auto& wall_history = thread_wall_history_[t];
    wall_history.clear();
    std::vector<geometry::WallContact> mesh_contacts;
#pragma omp for schedule(static)
    for (size_t s = 0; s < sphere_centre_.size(); ++s) {
      const ContactSide& side = sphere_side_[s];
      const uint32_t c = sphere_owner_[s];
      auto apply = [&](const geometry::WallContact& wc, const Eigen::Vector3d& surface_velocity) {
        ContactWall wall;
        wall.point = wc.point;
        wall.normal = wc.normal;
        wall.surface_velocity = surface_velocity;
        const uint64_t key = WallKey(sphere_key_[s], wc.wall.value, wc.triangle);
        const auto it = history_.find(key);
        ContactState st = it == history_.end() ? ContactState{} : it->second;
        const auto f = law.ComputeSphereWall(side, wall, dt,
                                             model_.Pair(material_of(static_cast<uint32_t>(s)),
                                                         model_.WallMaterial(wc.wall.value)),
                                             &st);
        if (!f) return;
        force[c] += f->force_i;
        torque[c] += f->torque_i;
        wall_history.emplace_back(key, st);
      };
      geometry::WallContact wc;
      for (size_t w = 0; w < cfg.walls.plates.size(); ++w) {
        const geometry::Plate& plate = cfg.walls.plates[w];
        // Farther from the plate's plane than a radius: no contact (cheap test first).
        if (std::abs((side.centre - plate.centre).dot(plate_normal_[w])) >= side.radius) continue;
        if (geometry::SpherePlateContact(side.centre, side.radius, plate, &wc)) apply(wc, plate.properties.surface_velocity);
      }
      for (const auto& mesh : cfg.walls.meshes) {
        mesh_contacts.clear();
        geometry::SphereMeshContacts(side.centre, side.radius, mesh, &mesh_contacts);
        for (const auto& m : mesh_contacts) apply(m, mesh.properties.surface_velocity);
      }
    }
  }

  // Reduce in thread order: the sum, and so the run, depends on the thread count only.
  for (size_t c = 0; c < clumps; ++c) {
    Eigen::Vector3d f = cfg.shapes[state_.shape[c]].mass * cfg.gravity, m = Eigen::Vector3d::Zero();
    for (int t = 0; t < threads; ++t) {
      f += thread_force_[static_cast<size_t>(t) * clumps + c];
      m += thread_torque_[static_cast<size_t>(t) * clumps + c];
    }
    state_.force[c] = f;
    state_.torque[c] = m;
  }
  next_history_.clear();
  for (size_t k = 0; k < pairs.size(); ++k) {
    if (pair_active_[k]) next_history_.emplace(PairKey(sphere_key_[pairs[k].i], sphere_key_[pairs[k].j]), pair_state_[k]);
  }
  for (const auto& per_thread : thread_wall_history_) {
    for (const auto& [key, st] : per_thread) next_history_.emplace(key, st);
  }
  history_.swap(next_history_);
}

void DemWorld::IntegrateSecondHalf() { Integrate(/*drift=*/false); }

EngineError DemWorld::RemoveStage() {
  for (size_t c = 0; c < state_.size(); ++c) {
    if (!state_.position[c].allFinite() || !state_.velocity[c].allFinite() || !state_.body_rate[c].allFinite() ||
        !state_.force[c].allFinite()) {
      return EngineError::Numerical(Format(
          "t = %.6f s: clump %u has a non-finite %s; the step (%.3g s) is too large for a contact or a force "
          "diverged",
          state_.time, state_.id[c], state_.position[c].allFinite() ? "velocity or force" : "position",
          model_.config().time_step));
    }
  }
  const geometry::Aabb& domain = model_.config().domain;
  if (domain.empty()) return EngineError::Ok();
  size_t keep = 0;
  for (size_t c = 0; c < state_.size(); ++c) {
    if (!domain.Contains(state_.position[c])) {
      removed_.push_back({state_.id[c], state_.time, state_.position[c], state_.velocity[c]});
      continue;
    }
    if (keep != c) {
      state_.id[keep] = state_.id[c];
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
  if (keep != state_.size()) {
    for (auto* v : {&state_.position, &state_.velocity, &state_.body_rate, &state_.force, &state_.torque}) v->resize(keep);
    state_.id.resize(keep);
    state_.shape.resize(keep);
    state_.orientation.resize(keep);
    neighbours_.Invalidate();
  }
  return EngineError::Ok();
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

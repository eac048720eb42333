// A DEM world: clumps of spheres among walls, stepped by a fixed sequence of named stages
// (STYLE.md 2, Box2D's b2World_Step):
//
//   kInsert       new clumps enter (feed inlets; explicit AddClump between steps)
//   kIntegrate1   half kick with last step's forces, drift (velocity Verlet, quaternions)
//   kNeighbours   sphere centres from the clumps; Verlet list update
//   kContacts     gravity, sphere-sphere and sphere-wall contact forces and torques
//   kIntegrate2   half kick with the new forces
//   kRemove       NaN/Inf guard; clumps leaving the domain are removed as lost
//
// Each stage is one function, timed into StepProfile. Contact forces see the half-step
// velocities, as in LAMMPS's velocity Verlet. Contact history (the tangential spring, the
// rolling spring) is kept per contact, keyed by the stable ids of the two spheres (or the
// sphere and the wall feature), so removing clumps does not shift it onto other contacts.
// Forces are summed in the fixed order of the pair list, so a run is bit-reproducible.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "engine/dem/neighbor/verlet_list.h"
#include "engine/dem/world/dem_model.h"

namespace sorter::engine::dem {

enum class Stage { kInsert = 0, kIntegrate1, kNeighbours, kContacts, kIntegrate2, kRemove, kCount };
const char* StageName(Stage s);

struct StepProfile {
  std::array<double, static_cast<size_t>(Stage::kCount)> seconds{};  // accumulated wall time
  long long steps = 0;
  long long sphere_steps = 0;
  long long contacts = 0;  // accumulated active contacts
};

// The mutable part: clumps as per-component arrays (STYLE.md 5).
struct DemState {
  std::vector<uint32_t> id;                 // stable clump id
  std::vector<int> shape;                   // index into the model's shapes
  std::vector<Eigen::Vector3d> position;    // m, centre of mass
  std::vector<Eigen::Vector3d> velocity;    // m/s
  std::vector<Eigen::Quaterniond> orientation;  // body -> world
  std::vector<Eigen::Vector3d> body_rate;   // rad/s, body frame
  std::vector<Eigen::Vector3d> force;       // N, world, from the last contact stage
  std::vector<Eigen::Vector3d> torque;      // N m, world
  double time = 0.0;
  long long step = 0;
  size_t size() const { return id.size(); }
};

// A clump a source hands to the insert stage.
struct NewClump {
  int shape = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();   // m, centre of mass
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();   // m/s
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d body_rate = Eigen::Vector3d::Zero();  // rad/s, body frame
};

// Something that adds clumps while the world runs (a feed inlet). Called once per step at
// the insert stage with the state as it is; the source must place its clumps apart from
// every clump and wall (it knows its region; a world-wide overlap test per insertion would
// cost O(N)), the world still refuses non-finite values and positions outside the domain.
class ClumpSource {
 public:
  virtual ~ClumpSource() = default;
  virtual void Emit(const DemState& state, std::vector<NewClump>* out) = 0;
};

struct RemovedClump {
  uint32_t id;
  double time;
  Eigen::Vector3d position, velocity;
};

class DemWorld {
 public:
  // `threads` workers share the contact stage; results are bit-identical for a fixed
  // thread count (each thread sums into its own buffer; buffers are added in thread order).
  explicit DemWorld(const DemModel& model, int threads = 1);

  // Adds a clump; InvalidConfig if it would overlap a clump or a wall (explicit particles
  // must start apart) or lies outside the domain. Returns its id in *id.
  EngineError AddClump(int shape, const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                       const Eigen::Quaterniond& orientation, const Eigen::Vector3d& body_rate, uint32_t* id = nullptr);

  // Registers a source for the insert stage; not owned, must outlive the world.
  void AddSource(ClumpSource* source) { sources_.push_back(source); }

  // One step. kNumerical (time, particle, cause) when the state turns NaN/Inf.
  EngineError Step();

  const DemState& state() const { return state_; }
  const StepProfile& profile() const { return profile_; }
  const std::vector<RemovedClump>& removed() const { return removed_; }
  double KineticEnergy() const;
  double PotentialEnergy() const;   // gravity, relative to the origin
  size_t contact_count() const { return history_.size(); }

 private:
  EngineError InsertStage();
  // Appends a clump whose placement has been checked; returns its id.
  uint32_t Append(const NewClump& clump);
  void IntegrateFirstHalf();
  void NeighbourStage();
  void ContactStage();
  void IntegrateSecondHalf();
  // Half kick of every clump with its current force and torque, then (first half) drift.
  void Integrate(bool drift);
  EngineError RemoveStage();

  void UpdateSpheres();
  void UpdateSides();

  const DemModel& model_;
  DemState state_;
  StepProfile profile_;
  std::vector<RemovedClump> removed_;
  uint32_t next_id_ = 0;
  std::vector<ClumpSource*> sources_;
  std::vector<NewClump> emitted_;

  // Spheres, rebuilt from the clumps every step.
  std::vector<Eigen::Vector3d> sphere_centre_;
  std::vector<double> sphere_radius_;
  std::vector<uint32_t> sphere_owner_;    // clump index
  std::vector<uint64_t> sphere_key_;      // clump id << 5 | local index: stable across removals
  std::vector<ContactSide> sphere_side_;  // what contacts need of each sphere, once per step
  std::vector<Eigen::Vector3d> plate_normal_;  // by plate, from the model
  VerletList neighbours_;
  std::unordered_map<uint64_t, ContactState> history_;  // sphere pair or sphere-wall keys
  std::unordered_map<uint64_t, ContactState> next_history_;

  // Contact-stage scratch, reused between steps.
  int threads_ = 1;
  std::vector<Eigen::Vector3d> thread_force_, thread_torque_;  // threads x clumps
  std::vector<ContactState> pair_state_;                       // by pair
  std::vector<char> pair_active_;
  std::vector<std::vector<std::pair<uint64_t, ContactState>>> thread_wall_history_;
};

}  // namespace sorter::engine::dem

// A DEM world: clumps of spheres among walls, stepped by a fixed sequence of named stages
// (STYLE.md 2, Box2D's b2World_Step):
//
//   kInsert       new clumps enter (feed inlets; explicit AddClump between steps)
//   kIntegrate1   half kick with last step's forces, drift (velocity Verlet, quaternions;
//                 single spheres of isotropic inertia skip all rotation work, see point_sphere_)
//   kNeighbours   sphere centres from the clumps; Verlet list update
//   kContacts     gravity, sphere-sphere and sphere-wall contact forces and torques
//   kIntegrate2   half kick with the new forces
//   kForcing      velocity updates from outside the contact model (drag of the jets): each
//                 registered ClumpForcing in turn, on the state after the full step
//   kRemove       NaN/Inf guard; clumps leaving the domain are removed as lost; every
//                 kGuardInterval steps the runaway guard (below)
//   kControl      each registered StepControl on the finished step (the sorter senses,
//                 commands its valves and settles fates): MuJoCo's point between
//                 mj_step1 and mj_step2, moved to the step's end because our actuators
//                 (the jets) act through the forcing stage of the next step
//
// Run-time guards. A step too large for the contact stiffness is refused by DemModel, but
// a scene can still diverge (a step near the limit with a stiff multi-contact bed, a
// forcing gone wrong). Two detectors stop such a run with kNumerical naming the simulated
// time, the clump, the measured value, the bound and the likely cause:
//  - NaN/Inf: every step, in the second half kick's pass (no extra pass).
//  - Runaway: every kGuardInterval steps, O(clumps) (dem_bench, 5000-sphere bed: remove
//    stage 0.004 % -> 0.03 % of the step, the step unchanged within the noise):
//    * speed bound: no clump's centre speed, nor its spin times its reach (farthest sphere
//      surface from the centre of mass), may exceed max_speed. Derived unless
//      DemModelConfig::max_speed is set:
//        max_speed = kSpeedBoundFactor * max(1 m/s, fastest wall surface, fastest clump
//                    ever added or inserted, sqrt(2 |g| L) + |g| t if the domain is empty,
//                    every forcing's MaxSpeed()),
//      L the domain's diagonal (the largest fall inside it). Every legitimate source of
//      speed is in the max (a clump can gain at most a few times the fastest of them in a
//      collision chain), so a factor of 10 never fires on sound physics, while a runaway
//      contact grows its energy by a constant factor per contact and crosses it within a
//      few contacts. A forcing that does not state its MaxSpeed (the default, +inf) turns
//      the speed bound off: no false alarm for an unknown energy input.
//    * energy of a closed scene: with no source, no forcing and no moving wall, KE + PE
//      (gravity) can only fall (contacts dissipate, or store elastic energy that the sum
//      does not count). A rise above the value when the clump set last changed by more
//      than kEnergyTolerance * (KE0 + sum m (|g| L + (1 m/s)^2 / 2)) (L as above, or the
//      clumps' initial extent with an empty domain) stops the run. The tolerance covers
//      velocity Verlet's bounded energy error (~(pi dt / t_c)^2 / 8 of the contact energy,
//      < 1 % at 20 steps per contact) and the discrete onset of contacts.
//
// Each stage is one function, timed into StepProfile. Contact forces see the half-step
// velocities, as in LAMMPS's velocity Verlet.
//
// Point-sphere path (docs/dem-performance.md). When every shape of the model is one sphere
// at its centre of mass with isotropic inertia (all_point_), sphere k is clump k and the
// step takes lean versions of the same stages: the first half kick also writes the contact
// view (sphere_hot_, sphere_kin_) and does the Verlet displacement check (no separate pass
// in kNeighbours); the sphere-sphere kernel (PointRow) uses levers along the normal; plates are tested only for the spheres that were within reach of them when the
// list was built (plate_near_), and a contact inside a plate takes the fused law
// (FusedPlateContact). Same model, other operations: the last bits differ from the general
// path (tests/engine/dem/world/dem_point_path_test.cc checks the two agree). With one
// shape and no rolling (uniform_, dem_world_uniform.cc) the stages read the state arrays
// themselves (no contact view), scan the list without branches into a buffer of touching
// candidates, and compute those four at a time in vector lanes (UniformBatches).
//
// The contact law is written once. The linear spring-dashpot and Coulomb spring that the
// fused kernels (FusedRow, FusedPlateContact, PointRow, UniformBatches) evaluate is the
// template code of engine/dem/contact/linear_coulomb_law.h, instantiated for one contact
// in doubles and for four in vector lanes, and the sub-models call the same code; the
// kernels differ only in how they get the geometry and where they sum the forces.
//
// Contact history (the tangential spring, the rolling spring) belongs to a contact, named
// by the stable keys of its two spheres (clump id << 5 | sphere) or of the sphere and the
// wall feature, so removing clumps does not shift it onto other contacts. It is stored in
// arrays: one slot per pair of the Verlet list (handed to the new list by a sorted merge
// on the pair key once per rebuild; sphere keys grow with the sphere index, so the list's
// (i, j) order is key order) and a key-sorted list of sphere-wall contacts.
//
// Determinism: every thread owns a fixed range of spheres (cut by the pair counts of the
// current list) and sums into its own force buffer, in pair order; buffers are added in
// thread order. So a run is bit-reproducible for a fixed thread count. The number of
// threads a step actually uses follows from the sphere count (SetThreads); every stage
// runs in at most one parallel region (the contact stage with one barrier inside).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "engine/core/state_stream.h"
#include "engine/dem/neighbor/verlet_list.h"
#include "engine/dem/world/dem_model.h"
#include "engine/geometry/sphere_wall_contact.h"

namespace sorter::engine::dem {

enum class Stage { kInsert = 0, kIntegrate1, kNeighbours, kContacts, kIntegrate2, kForcing, kRemove, kControl, kCount };
const char* StageName(Stage s);

// The kernels of the step, chosen once from the model when the world is built (the essay
// below, "Point-sphere path" and "The contact law is written once"; docs/dem-performance.md).
// Runs, results and benchmarks name the one they took, so a benchmark shows which path it
// measured.
enum class StepKernel {
  kSubModels,     // any contact models: ContactLaw's sub-model calls for every contact
  kFusedClumps,   // linear spring-dashpot + Coulomb spring (no or constant-torque rolling),
                  // any shapes: FusedRow, the staged integration over clumps
  kPointSpheres,  // the same law, every shape one sphere at its centre of mass: PointRow,
                  // the first half kick writing the contact view
  kUniform,       // point spheres of one shape, no rolling: the state read in place, the
                  // touching pairs four at a time in vector lanes (dem_world_uniform.cc)
};
const char* StepKernelName(StepKernel k);  // "sub_models", "fused_clumps", "point_spheres", "uniform"

struct StepProfile {
  std::array<double, static_cast<size_t>(Stage::kCount)> seconds{};  // accumulated wall time
  long long steps = 0;
  long long sphere_steps = 0;
  long long contacts = 0;  // accumulated active contacts
  long long peak_clumps = 0, peak_spheres = 0;  // the most at the end of any step
};

// The mutable part: clumps as per-component arrays (STYLE.md 5).
//
// A clump is known by its id. The index of a clump may change from step to step: removal
// closes the gaps, and on the uniform point path the neighbour stage may reorder the
// clumps in space (DemWorld::SortClumpsSpatially), so ids need not increase with it.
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

// Something that changes clump velocities after each step's second half kick (the air
// drag of the nozzle jets). Splitting it off the contact forces lets a stiff drag be
// integrated exactly (a relaxation toward the air velocity) instead of by the explicit
// kick. It must keep every value finite; the world checks the state again next step.
class ClumpForcing {
 public:
  virtual ~ClumpForcing() = default;
  virtual void Apply(double time, double dt, DemState* state) = 0;
  // m/s, the fastest speed this forcing can give a clump (a drag relaxation: the fastest
  // air), for the world's runaway guard. +inf (the default) = unknown: the speed bound off.
  virtual double MaxSpeed() const { return std::numeric_limits<double>::infinity(); }
};

class DemWorld;

// Something that reads the finished step and acts on the scene: a sorter senses the
// particles, commands its valves (read by its forcing in the next steps) and removes what
// its containers caught. Called once per step at kControl, after the remove stage, the
// clock's advance and the runaway guard, so it sees the state at the step's end time t
// (t_prev the step's start). It may call RemoveClumps; an error stops the step's caller.
class StepControl {
 public:
  virtual ~StepControl() = default;
  virtual EngineError Control(double t_prev, double t, DemWorld* world) = 0;
};

struct RemovedClump {
  uint32_t id;
  double time;
  Eigen::Vector3d position, velocity;
};

class DemWorld {
 public:
  // `threads` workers share the step; results are bit-identical for a fixed thread count.
  explicit DemWorld(const DemModel& model, int threads = 1);

  // Adds a clump; InvalidConfig if it would overlap a clump or a wall (explicit particles
  // must start apart) or lies outside the domain. Returns its id in *id.
  EngineError AddClump(int shape, const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                       const Eigen::Quaterniond& orientation, const Eigen::Vector3d& body_rate, uint32_t* id = nullptr);

  // Registers a source for the insert stage; not owned, must outlive the world.
  void AddSource(ClumpSource* source) { sources_.push_back(source); }
  // Unregisters a source (one that has done its work, such as restoring a bed). Without
  // sources and forcings the world may keep its clumps in spatial order; the next step
  // rebuilds the neighbour list, which gives it the chance (SortClumpsSpatially).
  void RemoveSource(ClumpSource* source);

  // Registers a forcing for the forcing stage; not owned, must outlive the world.
  void AddForcing(ClumpForcing* forcing) { forcings_.push_back(forcing); }

  // Registers a control for the control stage; not owned, must outlive the world.
  void AddControl(StepControl* control) { controls_.push_back(control); }

  // Removes the clumps with these ids between steps (a container caught them); they are
  // not recorded in removed(), which lists clumps that left the domain. Unknown ids are
  // ignored. Returns how many were removed.
  size_t RemoveClumps(const std::vector<uint32_t>& ids);

  // One step. kNumerical (time, particle, cause) when the state turns NaN/Inf or the
  // runaway guard fires (see "Run-time guards" above).
  EngineError Step();

  // Run-time guard constants (see "Run-time guards" above).
  static constexpr long long kGuardInterval = 100;  // steps between runaway checks
  static constexpr double kSpeedBoundFactor = 10.0;
  static constexpr double kEnergyTolerance = 0.05;
  // m/s, the speed bound the next runaway check applies (+inf: off).
  double SpeedBound() const;

  // Changes the number of workers from the next step on (a benchmark times one settled
  // bed at several thread counts). The run stays reproducible for the same sequence of
  // thread counts; it is not bit-identical to a run at the new count from the start.
  //
  // `threads` is an upper bound: each step (after its insert stage) runs on
  //   min(threads, max(1, spheres / spheres per thread))
  // workers, spheres being the world's sphere count at that point, and spheres per thread
  // kSpheresPerThread for point-sphere models, kClumpSpheresPerThread when some shape is
  // a clump. A fork/join and its barriers cost more than a small scene's work, so small
  // scenes run on one thread; a clump's sphere carries more work (the clump's rigid-body
  // kicks and drift, its spheres' rotation into place), so clump scenes split sooner
  // (the seed's 100 g/s sorting run, ~2000 spheres: 1.4x faster on two threads from 500
  // on than on one; 250 gained nothing more). The count depends only on the
  // (deterministic) state, so a run stays bit-identical for the same configured thread
  // count; scenes below two per-thread counts are bit-identical to one thread, whatever is
  // configured.
  static constexpr size_t kSpheresPerThread = 2000;
  static constexpr size_t kClumpSpheresPerThread = 500;
  void SetThreads(int threads);
  int threads() const { return threads_; }

  const DemState& state() const { return state_; }
  const StepProfile& profile() const { return profile_; }
  StepKernel kernel() const { return kernel_; }
  long long neighbour_rebuilds() const { return neighbours_.rebuilds(); }
  const std::vector<RemovedClump>& removed() const { return removed_; }
  double KineticEnergy() const;
  double PotentialEnergy() const;   // gravity, relative to the origin
  // Contacts (sphere-sphere and sphere-wall) that carried a force in the last step.
  size_t contact_count() const { return contact_count_; }

  // Checkpoints (dem_world_state.cc, docs/checkpoints.md): everything the next steps read,
  // between steps. LoadState into a world built from the same model and thread count, with
  // the same sources and forcings registered, continues bit-identically; InvalidConfig
  // "state: ..." when the bytes do not fit this model. Wall-clock timings are not saved.
  void SaveState(StateWriter* out) const;
  EngineError LoadState(StateReader* in);

 private:
  // Constants of one material pair for the fused sphere-sphere kernel.
  struct PairConstants {
    double k_n_per_mass = 0.0, gamma_n_per_mass = 0.0;  // from the normal model's Prepare
    double k_t_ratio = 0.0;                              // k_t / k_n
    double damping_ratio = 0.0, mu = 0.0, mu_r = 0.0;
    bool rolling = false;                                // the rolling model must be called
  };
  // Everything of a sphere-sphere contact that depends only on the two clumps' shapes
  // (their masses and materials), for the fused kernel.
  struct PairKernel {
    double m_eff = 0.0, k_n = 0.0, gamma_n = 0.0, k_t = 0.0, gamma_t = 0.0, mu = 0.0;
    bool rolling = false;
  };
  // A Verlet pair's history key. Sphere keys grow with the sphere index, so for a pair
  // i < j this is also list order.
  static uint64_t PairKey(uint64_t key_i, uint64_t key_j) { return (key_i << 32) | key_j; }
  // m_eff: EffectiveMass of the two shapes, or the shape's mass against a wall.
  static PairKernel MakePairKernel(double m_eff, const PairConstants& pc);
  // One sphere-wall contact's history, kept sorted by sphere key.
  struct WallHistory {
    uint64_t sphere_key;
    uint32_t feature;  // wall id << 20 | (triangle + 1)
    ContactState state;
  };
  // What one thread produced in the contact stage.
  struct ThreadScratch {
    std::vector<WallHistory> wall_out;
    // UniformStep: the wall history of the part's spheres from the last step (its wall_out
    // then), while walls_by_part_ holds.
    std::vector<WallHistory> wall_in;
    std::vector<geometry::WallContact> mesh_contacts;
    size_t contacts = 0;
    long long first_bad = 0;  // KickUniform's checks of the part's clumps
    // KickUniform's drift ahead: the clumps near the Verlet limit, for the exact test
    // (TakeAhead); empty when the kick did not drift ahead.
    std::vector<size_t> ahead_candidates;
    bool outside = false;
    std::vector<size_t> odd_clumps;  // KickUniform's scratch
  };

  EngineError InsertStage();
  // Appends a clump whose placement has been checked; returns its id.
  uint32_t Append(const NewClump& clump);
  void IntegrateFirstHalf();
  void NeighbourStage();
  void ContactStage();
  void PrepareContactStage();  // buffers and scratch by part
  // Part p's contacts into its buffer (uniform path, threads > 1), its spheres' wall
  // history from walls.
  void UniformPart(int p, const std::vector<WallHistory>& walls);
  void FinishContactStage(long long first_bad, bool outside);  // checks, wall history, counts
  void IntegrateSecondHalf();
  // Half kick of every clump with its current force and torque, then (first half) drift.
  void Integrate(bool drift);
  EngineError RemoveStage();
  // The runaway guard (speed bound, closed-scene energy); called every kGuardInterval steps.
  EngineError GuardStage();
  // KE + PE now and the energy tolerance of a closed scene, when the clump set changed.
  void ResetEnergyBaseline();
  // Keeps the clumps for which keep(c) is true, in order; the rest are dropped.
  template <typename Keep>
  void Compact(Keep keep);

  // Sphere owner, key and radius: rebuilt only when clumps were added or removed.
  void UpdateSphereLayout();
  // Sphere centres (and, with sides, the contact view of every sphere) from the clumps.
  // With sides, also the Verlet list's displacement check: returns whether the list must
  // be rebuilt (VerletList::Update's `moved`).
  bool UpdateSpheres(bool sides);
  // step_threads_ from the sphere count (see SetThreads).
  void SelectStepThreads();
  // After a Verlet rebuild: history to the new pairs, work split between threads.
  void TransferPairHistory();
  // Uniform point path, at a list build: reorders the clumps by cell when their order has
  // drifted from the cells' (dem_world_order.cc). Returns whether it did.
  bool SortClumpsSpatially();
  void RemapHistoryKeys(const std::vector<uint32_t>& new_index_of_old);
  void PartitionSpheres();
  template <bool kFused>
  void ContactRange(size_t begin, size_t end, Eigen::Vector3d* force, Eigen::Vector3d* torque,
                    ThreadScratch* scratch);
  // The first wall-contact history entry of spheres [begin, end) (the end when empty).
  const WallHistory* WallHistoryFrom(size_t begin, size_t end) const;
  const WallHistory* WallHistoryFrom(size_t begin, size_t end, const std::vector<WallHistory>& history) const;
  // The wall history either whole in wall_history_ or, on UniformStep's steps, split by
  // part (walls_by_part_: scratch_[p].wall_in, in part order; their concatenation is
  // wall_history_). Gather before anything reads or changes wall_history_.
  void GatherWallHistory();
  void ScatterWallHistory();
  std::vector<WallHistory> WholeWallHistory() const;
  bool walls_by_part_ = false;
  void WallContacts(size_t s, const WallHistory*& cursor, const WallHistory* last, Eigen::Vector3d* force,
                    Eigen::Vector3d* torque, ThreadScratch* scratch) const;
  // Sphere-sphere contacts of row a of the Verlet list with the fused kernel.
  void FusedRow(size_t a, Eigen::Vector3d* force, Eigen::Vector3d* torque, size_t* contacts);
  // The same for a world of point spheres only (all_point_): sphere index = clump index,
  // levers along the normal. kOneShape: one shape pair kernel for the whole list.
  template <bool kOneShape>
  void PointRow(size_t a, Eigen::Vector3d* force, Eigen::Vector3d* torque, size_t* contacts);
  template <bool kOneShape>
  void PointRange(size_t begin, size_t end, Eigen::Vector3d* force, Eigen::Vector3d* torque, ThreadScratch* scratch);
  // The uniform point path (dem_world_uniform.cc): all_point_, one shape, the fused law
  // without rolling. Its stages read the state arrays themselves: no contact view.
  bool uniform_ = false;
  StepKernel kernel_ = StepKernel::kSubModels;  // from fused_, all_point_ and uniform_, set once
  struct CandidatePairs;
  void IntegrateUniform();
  // The first half kick and drift of clumps [c0, c1); true when the Verlet filter fires.
  bool DriftUniform(size_t c0, size_t c1, const double* ref, double limit);
  double DriftLimit() const;
  void FinishDrift(bool check, bool far);  // the exact Verlet test when the filter fired
  bool UniformStepReady() const;
  void UniformStep();  // first half kick, drift, contacts and second half kick: one region
  std::vector<uint8_t> far_by_part_;  // UniformStep's scratch
  void UniformRange(size_t begin, size_t end, const std::vector<WallHistory>& walls, Eigen::Vector3d* force,
                    Eigen::Vector3d* torque, ThreadScratch* scratch);
  void UniformBatches(CandidatePairs* candidates, int count, Eigen::Vector3d* force, Eigen::Vector3d* torque,
                      size_t* contacts);
  // Clumps [c0, c1): the force (with buffers > 0: the weight plus the first `buffers`
  // parts' buffers, in part order; else the state's as it is), the second half kick and
  // the remove stage's checks (into scratch->first_bad, scratch->outside).
  // The second half kick of clumps [c0, c1) with the buffers of parts 0 .. buffers - 1.
  // With a wait_tag (UniformStep), the clumps within an earlier part's reach are kicked
  // only once every earlier part has flagged its contacts done with that tag.
  void KickUniform(size_t c0, size_t c1, int buffers, bool bounded, ThreadScratch* scratch, uint64_t wait_tag = 0);
  // UniformStep: each part flags the step's tag when its contacts are in its buffer, so a
  // part waits for the earlier ones only where their partners reach into it, and not at a
  // barrier (one a step less).
  struct alignas(64) PartFlag {
    std::atomic<uint64_t> done{0};
  };
  std::unique_ptr<PartFlag[]> part_done_;
  // The next step's first half kick and drift, done ahead by KickUniform while the forces
  // are at hand, when nothing can change the state between the steps (a closed scene: no
  // sources, no forcings): the velocities, spins and positions IntegrateUniform would
  // compute, the same expressions and bits. The next first half kick swaps them in. Any
  // change to the clumps (added, removed, reordered, loaded) drops them (ahead_valid_).
  std::vector<Eigen::Vector3d> ahead_velocity_, ahead_rate_, ahead_position_;
  bool ahead_valid_ = false;
  bool DriftAhead() const;  // whether this step's kick drifts ahead
  bool TakeAhead();         // swaps the drift done ahead in; false if there is none
  void PrepareAhead();      // sizes the arrays ahead (before the kick)
  void FinishAhead();       // after the kick: whether the arrays ahead are valid
  size_t part_done_size_ = 0;
  uint64_t step_tag_ = 0;
  // What the wall contacts read of sphere s: the contact view, or on the uniform path the state.
  const Eigen::Vector3d& SphereCentre(size_t s) const {
    return uniform_ ? state_.position[s] : sphere_hot_[s].centre;
  }
  // The first half kick and drift of a point-sphere world: also writes the contact view
  // (sphere_hot_, sphere_kin_) and does the Verlet displacement check in the same pass.
  // (The second half kick is done by the contact stage: KickPoint.)
  void IntegratePoints();
  // The second half kick of point clump c, then the remove stage's checks of the state it
  // leaves: 0 fine, 1 non-finite, 2 outside the domain (bounded: the domain is not empty).
  int KickPoint(size_t c, bool bounded);
  int CheckPoint(size_t c, bool bounded) const;
  // A plate contact of point sphere s whose centre projects inside the plate, with the
  // fused law (the same model as ComputeSphereWall). False: take the general path.
  bool FusedPlateContact(size_t s, size_t w, const WallHistory* mine, const WallHistory* mine_end,
                         Eigen::Vector3d* force, Eigen::Vector3d* torque, ThreadScratch* scratch) const;

  const DemModel& model_;
  DemState state_;
  StepProfile profile_;
  std::vector<RemovedClump> removed_;
  uint32_t next_id_ = 0;
  std::vector<ClumpSource*> sources_;
  std::vector<ClumpForcing*> forcings_;
  std::vector<StepControl*> controls_;
  std::vector<NewClump> emitted_;
  int threads_ = 1;
  int step_threads_ = 1;  // workers of the current step (see SetThreads)
  size_t contact_count_ = 0;
  // By shape: one sphere at the centre of mass with isotropic inertia. Its clumps keep the
  // identity orientation, so body_rate is also the world rate, and skip all rotation work.
  std::vector<uint8_t> point_sphere_;
  // Every shape is a point sphere: sphere k is clump k, and the step takes the point path
  // (IntegratePoints, PointRow). point_moved_: the first half kick's displacement check.
  bool all_point_ = false;
  bool point_moved_ = true;

  // Spheres. Layout (owner, key, radius, ...) changes only with the set of clumps; the
  // centres and sides are refreshed every step.
  bool layout_valid_ = false;
  bool centres_valid_ = false;  // centres match the clumps (AddClump's overlap test)
  std::vector<uint32_t> clump_sphere_;    // first sphere of each clump, plus one entry
  std::vector<uint32_t> sphere_owner_;    // clump index
  std::vector<uint64_t> sphere_key_;      // clump rank << 5 | local index: grows with the index
  // By clump, the key the contact history knows it by: its id until a spatial sort, then
  // its index at the sort (saved). Ranks increase with the index (the history merges rely
  // on it), stay below next_id_, and a clump added later gets its id, above them all.
  std::vector<uint32_t> clump_rank_;
  std::vector<double> sphere_radius_;
  std::vector<uint16_t> sphere_material_;
  std::vector<Eigen::Vector3d> sphere_centre_;
  // What contacts need of each sphere, refreshed once per step: the centre and radius (all
  // a Verlet pair's distance test reads) apart from the rest (read only by touching pairs).
  struct SphereHot {
    Eigen::Vector3d centre;
    double radius;
  };
  struct SphereKin {
    Eigen::Vector3d velocity, omega, com;
    uint32_t owner, shape;  // the clump and its shape
  };
  std::vector<SphereHot> sphere_hot_;
  std::vector<SphereKin> sphere_kin_;
  // The full contact view of sphere s (for the wall contacts and the general law).
  ContactSide Side(size_t s) const;
  // By shape: h / mass, h / J (isotropic point spheres), the weight; h = dt / 2.
  std::vector<double> shape_kick_v_, shape_kick_w_;
  std::vector<Eigen::Vector3d> shape_weight_;
  std::vector<double> shape_mass_, shape_inertia_;
  // Set by the second half kick for the remove stage: the first clump with a non-finite
  // state (or the clump count), and whether some clump left the domain.
  long long first_bad_ = 1LL << 62;
  bool outside_ = false;
  std::vector<Eigen::Vector3d> plate_normal_;  // by plate, from the model
  // By plate, what the contact stage reads of it (a compact copy of the Plate), and by
  // shape x plate the fused kernel's constants of the sphere-plate pair (m* = the mass).
  struct PlateView {
    Eigen::Vector3d centre, normal, u, v, surface_velocity;
    double half_u, half_v;
    bool one_sided;
    uint32_t feature;
  };
  std::vector<PlateView> plate_view_;
  std::vector<PairKernel> plate_kernel_;
  // By sphere, the plates (bit w: plate w) it may touch before the Verlet list is rebuilt:
  // at the build its centre was within r + skin of the plate's plane, and until the next
  // build it moves less than skin / 2. Derived from the list (UpdatePlateNear); with more
  // than 32 plates every plate is tested.
  std::vector<uint32_t> plate_near_;
  void UpdatePlateNear();   // plate_near_ (UpdatePlateMasks) and wall_spheres_
  void UpdatePlateMasks();
  // The spheres whose wall contacts must be tested (a plate within reach, or every sphere
  // with a mesh), ascending: the uniform path visits only these.
  std::vector<uint32_t> wall_spheres_;

  // Runaway guard state (GuardStage).
  std::vector<double> shape_reach_;     // m, by shape: farthest sphere surface from the com
  double wall_speed_ = 0.0;             // m/s, fastest wall surface
  double added_speed_ = 0.0;            // m/s, fastest clump added or inserted (with spin)
  double domain_diagonal_ = 0.0;        // m, 0 with an empty domain
  bool energy_baseline_valid_ = false;  // reset when clumps are added or removed by id
  double energy_baseline_ = 0.0;        // J, KE + PE when the clump set last changed
  double energy_tolerance_ = 0.0;       // J
  VerletList neighbours_;

  // Law: the fused kernel (linear spring-dashpot, Coulomb spring, no or constant-torque
  // rolling) or the general sub-model calls.
  bool fused_ = false;
  std::vector<PairConstants> pair_constants_;  // by material pair
  // By pair of shapes (shape_i * shapes + shape_j); empty when there are too many shapes,
  // then the kernel builds the entry per contact (the same bits).
  std::vector<PairKernel> shape_kernel_;

  // Pair history, one slot per Verlet pair, meaningful only while the pair touches. The
  // tangential spring apart from the rolling part: the fused kernel streams only xi.
  struct RollingHistory {
    Eigen::Vector3d torque = Eigen::Vector3d::Zero();
    double angle = 0.0;
  };
  std::vector<uint64_t> pair_key_, old_pair_key_;
  std::vector<uint8_t> pair_touching_, old_pair_touching_;
  std::vector<Eigen::Vector3d> pair_xi_, old_pair_xi_;
  std::vector<RollingHistory> pair_rolling_, old_pair_rolling_;  // general law only
  std::vector<WallHistory> wall_history_, next_wall_history_;

  // Contact-stage work split and scratch, reused between steps.
  bool partition_valid_ = false;
  std::vector<size_t> part_begin_;                 // threads + 1 sphere boundaries
  // By part (uniform path): its buffer's entries from part_begin_ up to this one are
  // zeroed and used (the farthest partner of its rows, plus two).
  std::vector<size_t> part_reach_;
  // (threads - 1) x clumps; on the uniform path with threads > 1, threads x clumps
  std::vector<Eigen::Vector3d> thread_force_, thread_torque_;
  std::vector<ThreadScratch> scratch_;
};

}  // namespace sorter::engine::dem

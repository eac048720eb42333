// DemWorld::SaveState / LoadState (dem_world.h, docs/checkpoints.md): the world's state
// between two steps, so that a checkpointed run resumed in a fresh world continues bit for
// bit. ALL of DemWorld's serialization lives here: whoever adds or changes a member of
// DemWorld decides here whether the next steps read it (then it is saved) or whether it
// is derived, scratch, or wall-clock (then it is rebuilt or left alone), and keeps the
// list below in step. The round-trip tests (tests/engine/dem/world/dem_world_state_test.cc
// and tests/engine/sorting/run/sorting_resume_test.cc) fail on a member that was missed.
//
// Member                         treatment
// model_, threads_               the constructor's (the caller builds the same world)
// state_ (all arrays, time, step) saved
// clump_rank_                    saved (after a spatial sort not derivable from the ids)
// profile_.steps/sphere_steps/contacts  saved (they are results); profile_.seconds: wall
//                                time, not saved (a resumed run times its own attempt)
// removed_, next_id_             saved
// sources_, forcings_            registered by the owner before LoadState (not owned)
// emitted_                       scratch
// step_threads_                  saved (SelectStepThreads recomputes it each step anyway)
// contact_count_                 saved
// point_sphere_, shape_*, plate_normal_, wall_speed_, domain_diagonal_, fused_,
// pair_constants_, shape_kernel_, all_point_, uniform_, plate_view_, plate_kernel_  from
//                                the model (constructor)
// point_moved_                   set by the next first half kick before any read
// plate_near_, wall_spheres_     derived from the Verlet list: cleared by LoadState, rebuilt
//                                by the next neighbour stage
// added_speed_, energy_baseline_valid_, energy_baseline_, energy_tolerance_  saved
// layout_valid_, clump_sphere_, sphere_owner_, sphere_key_, sphere_radius_,
// sphere_material_               rebuilt from state_ (UpdateSphereLayout)
// centres_valid_, sphere_centre_ rebuilt from state_ (UpdateSpheres(false))
// sphere_hot_, sphere_kin_       refreshed by the next neighbour stage (point path: by the
//                                next first half kick; unused on the uniform path) before any read
// first_bad_, outside_           set by the next second half kick (point path: by the next
//                                contact stage) before any read
// neighbours_                    a valid list is rebuilt from the centres it was built
//                                from (saved), which gives the same pairs in the same
//                                order; an invalid one stays invalid
// pair_key_, pair_touching_, pair_xi_, pair_rolling_  saved (one slot per Verlet pair;
//                                xi and rolling as zeros where the pair does not touch)
// old_pair_*                     scratch of TransferPairHistory
// wall_history_                  saved; next_wall_history_ scratch. On UniformStep's steps
//                                the history is split by part (walls_by_part_,
//                                scratch_[p].wall_in) and saved as their concatenation,
//                                which is what wall_history_ would hold
// partition_valid_, part_begin_, part_reach_  recomputed from the list and its reference
//                                centres (PartitionSpheres)
// thread_force_, thread_torque_, scratch_, far_by_part_  scratch of the contact stage
// ahead_velocity_, ahead_rate_, ahead_position_, ahead_valid_  the next drift
//                                done ahead by the kick: dropped by LoadState (the next
//                                step drifts as usual, the same bits)
// part_done_, part_done_size_, step_tag_  UniformStep's flags (any tag works)
#include <algorithm>
#include <string>

#include "engine/dem/world/dem_world.h"

namespace sorter::engine::dem {
namespace {

// Bumped when the layout below changes; a state of another layout is refused.
constexpr uint32_t kDemWorldStateVersion = 2;  // 2: clump ranks

void SaveContactState(StateWriter* w, const ContactState& s) {
  w->Dense(s.xi);
  w->Dense(s.rolling_torque);
  w->Pod(s.rolling_angle);
}

bool LoadContactState(StateReader* r, ContactState* s) {
  return r->Dense(&s->xi) && r->Dense(&s->rolling_torque) && r->Pod(&s->rolling_angle);
}

}  // namespace

void DemWorld::SaveState(StateWriter* w) const {
  w->Section("dem_world");
  w->Pod(kDemWorldStateVersion);
  // What the state must fit: the model's shapes and walls, the configured threads.
  w->Size(model_.config().shapes.size());
  w->Size(model_.config().walls.plates.size());
  w->Size(model_.config().walls.meshes.size());
  w->Pod(model_.config().time_step);
  w->Pod<int32_t>(threads_);
  w->Bool(fused_);

  w->Section("dem_world.clumps");
  w->PodVector(state_.id);
  w->PodVector(clump_rank_);
  w->PodVector(state_.shape);
  w->DenseVector(state_.position);
  w->DenseVector(state_.velocity);
  w->Size(state_.orientation.size());
  for (const Eigen::Quaterniond& q : state_.orientation) w->Dense(q.coeffs());
  w->DenseVector(state_.body_rate);
  w->DenseVector(state_.force);
  w->DenseVector(state_.torque);
  w->Pod(state_.time);
  w->Pod<int64_t>(state_.step);

  w->Section("dem_world.counters");
  w->Pod<int64_t>(profile_.steps);
  w->Pod<int64_t>(profile_.sphere_steps);
  w->Pod<int64_t>(profile_.contacts);
  w->Vector(removed_, [](StateWriter& o, const RemovedClump& c) {
    o.Pod(c.id);
    o.Pod(c.time);
    o.Dense(c.position);
    o.Dense(c.velocity);
  });
  w->Pod(next_id_);
  w->Pod<int32_t>(step_threads_);
  w->Size(contact_count_);
  w->Pod(added_speed_);
  w->Bool(energy_baseline_valid_);
  w->Pod(energy_baseline_);
  w->Pod(energy_tolerance_);

  w->Section("dem_world.neighbours");
  const bool list_valid = neighbours_.valid();
  w->Bool(list_valid);
  if (list_valid) w->DenseVector(neighbours_.reference());

  w->Section("dem_world.history");
  // A slot means something only while its pair touches (the others hold whatever an
  // earlier list left in the reused buffer, and are never read): those are written as
  // zeros, so that equal states give equal bytes.
  w->PodVector(pair_key_);
  w->PodVector(pair_touching_);
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  auto touching = [this](size_t k) { return k < pair_touching_.size() && pair_touching_[k] != 0; };
  w->Size(pair_xi_.size());
  for (size_t k = 0; k < pair_xi_.size(); ++k) w->Dense(touching(k) ? pair_xi_[k] : zero);
  w->Size(pair_rolling_.size());
  for (size_t k = 0; k < pair_rolling_.size(); ++k) {
    w->Dense(touching(k) ? pair_rolling_[k].torque : zero);
    w->Pod(touching(k) ? pair_rolling_[k].angle : 0.0);
  }
  w->Vector(WholeWallHistory(), [](StateWriter& o, const WallHistory& h) {
    o.Pod(h.sphere_key);
    o.Pod(h.feature);
    SaveContactState(&o, h.state);
  });
  w->Section("dem_world.end");
}

EngineError DemWorld::LoadState(StateReader* r) {
  const DemModelConfig& cfg = model_.config();
  uint32_t version = 0;
  size_t shapes = 0, plates = 0, meshes = 0;
  double time_step = 0.0;
  int32_t threads = 0;
  bool fused = false;
  if (!r->Section("dem_world") || !r->Pod(&version)) return r->error();
  if (version != kDemWorldStateVersion) {
    r->Fail("DEM world state version " + std::to_string(version) + ", this engine reads " +
            std::to_string(kDemWorldStateVersion));
    return r->error();
  }
  if (!r->Size(&shapes) || !r->Size(&plates) || !r->Size(&meshes) || !r->Pod(&time_step) || !r->Pod(&threads) ||
      !r->Bool(&fused)) {
    return r->error();
  }
  if (shapes != cfg.shapes.size() || plates != cfg.walls.plates.size() || meshes != cfg.walls.meshes.size() ||
      time_step != cfg.time_step || fused != fused_) {
    r->Fail("the DEM world state belongs to another model (shapes, walls, step or contact law differ)");
    return r->error();
  }
  if (threads != threads_) {
    r->Fail("the DEM world state was written with " + std::to_string(threads) + " threads, this world has " +
            std::to_string(threads_) + " (results are bit-identical only for the same count)");
    return r->error();
  }

  DemState s;
  std::vector<uint32_t> rank;
  size_t orientations = 0;
  if (!r->Section("dem_world.clumps") || !r->PodVector(&s.id) || !r->PodVector(&rank) || !r->PodVector(&s.shape) ||
      !r->DenseVector(&s.position) || !r->DenseVector(&s.velocity) || !r->Size(&orientations, 4 * sizeof(double))) {
    return r->error();
  }
  s.orientation.resize(orientations);
  for (Eigen::Quaterniond& q : s.orientation) {
    if (!r->Dense(&q.coeffs())) return r->error();
  }
  int64_t step = 0;
  if (!r->DenseVector(&s.body_rate) || !r->DenseVector(&s.force) || !r->DenseVector(&s.torque) ||
      !r->Pod(&s.time) || !r->Pod(&step)) {
    return r->error();
  }
  s.step = step;
  const size_t n = s.id.size();
  if (rank.size() != n || s.shape.size() != n || s.position.size() != n || s.velocity.size() != n || s.orientation.size() != n ||
      s.body_rate.size() != n || s.force.size() != n || s.torque.size() != n) {
    r->Fail("the clump arrays have different lengths");
    return r->error();
  }
  for (size_t c = 0; c < n; ++c) {
    if (s.shape[c] < 0 || s.shape[c] >= static_cast<int>(cfg.shapes.size())) {
      r->Fail("clump " + std::to_string(s.id[c]) + " has no shape " + std::to_string(s.shape[c]));
      return r->error();
    }
    if (c > 0 && !(rank[c - 1] < rank[c])) {
      r->Fail("clump ranks are not increasing");
      return r->error();
    }
  }
  std::vector<uint32_t> ids = s.id;
  std::sort(ids.begin(), ids.end());
  if (std::adjacent_find(ids.begin(), ids.end()) != ids.end()) {
    r->Fail("two clumps have the same id");
    return r->error();
  }

  int64_t steps = 0, sphere_steps = 0, contacts = 0;
  std::vector<RemovedClump> removed;
  uint32_t next_id = 0;
  int32_t step_threads = 1;
  size_t contact_count = 0;
  double added_speed = 0.0, energy_baseline = 0.0, energy_tolerance = 0.0;
  bool energy_valid = false;
  if (!r->Section("dem_world.counters") || !r->Pod(&steps) || !r->Pod(&sphere_steps) || !r->Pod(&contacts) ||
      !r->Vector(
          &removed,
          [](StateReader& in, RemovedClump* c) {
            return in.Pod(&c->id) && in.Pod(&c->time) && in.Dense(&c->position) && in.Dense(&c->velocity);
          },
          sizeof(uint32_t) + 7 * sizeof(double)) ||
      !r->Pod(&next_id) || !r->Pod(&step_threads) || !r->Size(&contact_count) || !r->Pod(&added_speed) ||
      !r->Bool(&energy_valid) || !r->Pod(&energy_baseline) || !r->Pod(&energy_tolerance)) {
    return r->error();
  }
  if (n > 0 && (next_id <= ids.back() || next_id <= rank.back())) {
    r->Fail("the next clump id is not above every clump's id and rank");
    return r->error();
  }
  if (step_threads < 1 || step_threads > threads_) {
    r->Fail("step threads " + std::to_string(step_threads) + " out of range");
    return r->error();
  }

  bool list_valid = false;
  std::vector<Eigen::Vector3d> reference;
  if (!r->Section("dem_world.neighbours") || !r->Bool(&list_valid)) return r->error();
  if (list_valid && !r->DenseVector(&reference)) return r->error();

  std::vector<uint64_t> pair_key;
  std::vector<uint8_t> pair_touching;
  std::vector<Eigen::Vector3d> pair_xi;
  std::vector<RollingHistory> pair_rolling;
  std::vector<WallHistory> wall_history;
  if (!r->Section("dem_world.history") || !r->PodVector(&pair_key) || !r->PodVector(&pair_touching) ||
      !r->DenseVector(&pair_xi) ||
      !r->Vector(
          &pair_rolling, [](StateReader& in, RollingHistory* h) { return in.Dense(&h->torque) && in.Pod(&h->angle); },
          4 * sizeof(double)) ||
      !r->Vector(
          &wall_history,
          [](StateReader& in, WallHistory* h) {
            return in.Pod(&h->sphere_key) && in.Pod(&h->feature) && LoadContactState(&in, &h->state);
          },
          sizeof(uint64_t) + sizeof(uint32_t) + 7 * sizeof(double)) ||
      !r->Section("dem_world.end")) {
    return r->error();
  }

  // Everything read: take it over.
  state_ = std::move(s);
  clump_rank_ = std::move(rank);
  ahead_valid_ = false;
  profile_ = StepProfile{};
  profile_.steps = steps;
  profile_.sphere_steps = sphere_steps;
  profile_.contacts = contacts;
  removed_ = std::move(removed);
  next_id_ = next_id;
  step_threads_ = step_threads;
  contact_count_ = contact_count;
  added_speed_ = added_speed;
  energy_baseline_valid_ = energy_valid;
  energy_baseline_ = energy_baseline;
  energy_tolerance_ = energy_tolerance;
  pair_key_ = std::move(pair_key);
  pair_touching_ = std::move(pair_touching);
  pair_xi_ = std::move(pair_xi);
  pair_rolling_ = std::move(pair_rolling);
  wall_history_ = std::move(wall_history);
  walls_by_part_ = false;
  for (ThreadScratch& s : scratch_) s.wall_in.clear();
  old_pair_key_.clear();
  old_pair_touching_.clear();
  old_pair_xi_.clear();
  old_pair_rolling_.clear();
  next_wall_history_.clear();

  // Derived: the sphere layout and centres, the Verlet list, the work split.
  layout_valid_ = false;
  centres_valid_ = false;
  UpdateSphereLayout();
  UpdateSpheres(/*sides=*/false);
  sphere_hot_.clear();
  sphere_kin_.clear();
  plate_near_.clear();  // derived from the list: rebuilt by the next neighbour stage
  wall_spheres_.clear();
  neighbours_ = VerletList(NeighborConfig{cfg.skin});
  neighbours_.set_threads(step_threads_);
  const size_t spheres = sphere_owner_.size();
  if (list_valid && reference.size() == spheres) {
    neighbours_.Update(reference, sphere_radius_, sphere_owner_);
    if (neighbours_.pairs().size() != pair_key_.size() || pair_touching_.size() != pair_key_.size() ||
        pair_xi_.size() != pair_key_.size() || (!fused_ && pair_rolling_.size() != pair_key_.size())) {
      r->Fail("the contact history does not match the rebuilt neighbour list");
      return r->error();
    }
  }
  partition_valid_ = false;
  part_begin_.clear();
  part_reach_.clear();
  return r->ok() ? EngineError::Ok() : r->error();
}

}  // namespace sorter::engine::dem

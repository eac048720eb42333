// The mass-flow inlet (PHYSICS.md §1): new clumps appear at rest, randomly placed and
// oriented, inside the feed box, so that the fed mass follows mass_flow * t and each
// component's share of it follows its mass fraction.
//
// At every insert stage the inlet owes mass_flow * t minus what it has fed. It picks the
// component furthest behind its share, a template of that component uniformly (our
// choice: the seed gives no number distribution over its CT shapes), and inserts it when
// half its mass is owed (so the fed mass stays within half a particle of the target).
// A clump is placed where its bounding sphere overlaps no other clump's bounding sphere
// (conservative, and checked against the clumps in the box only, which makes insertion
// O(clumps near the box) instead of O(all spheres)); after max_attempts failed draws it
// waits for the next step and counts one deferral. The box must lie clear of every wall
// (the caller checks; the transport study validates it against the chute).
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "engine/core/state_stream.h"
#include "engine/dem/world/dem_world.h"
#include "engine/geometry/aabb.h"

namespace sorter::engine::dem {

struct FeedComponent {
  std::vector<int> shapes;     // indices into the model's shapes, >= 1
  double mass_fraction = 1.0;  // of the fed mass; all components sum to 1
};

struct FeedInletConfig {
  geometry::Aabb box;           // m
  double mass_flow = 0.1;       // kg/s, > 0
  std::vector<FeedComponent> components;
  uint64_t seed = 1;
  int max_attempts = 20;        // placement draws per clump and step
};

class FeedInlet : public ClumpSource {
 public:
  FeedInlet(const DemModel& model, FeedInletConfig config);

  void Emit(const DemState& state, std::vector<NewClump>* out) override;

  long long inserted() const { return inserted_; }
  long long deferred() const { return deferred_; }
  double fed_mass() const { return fed_mass_; }
  const std::vector<double>& fed_mass_by_component() const { return component_mass_; }

  // Checkpoints (docs/checkpoints.md): the generator, what was fed and the next pick.
  // LoadState into an inlet built from the same model and config continues identically.
  void SaveState(StateWriter* out) const;
  EngineError LoadState(StateReader* in);

 private:
  void ChooseNext();
  bool Place(int shape, const std::vector<Eigen::Vector3d>& centres, const std::vector<double>& radii,
             NewClump* out);

  const DemModel& model_;
  FeedInletConfig config_;
  std::mt19937_64 rng_;
  std::vector<double> bounding_radius_;  // by shape
  double largest_bounding_radius_ = 0.0;
  std::vector<double> component_mass_;
  int next_component_ = 0;
  int next_shape_ = 0;
  double fed_mass_ = 0.0;
  long long inserted_ = 0;
  long long deferred_ = 0;
};

}  // namespace sorter::engine::dem

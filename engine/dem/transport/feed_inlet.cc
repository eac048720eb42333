#include "engine/dem/transport/feed_inlet.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/dem/transport/clump_shapes.h"

namespace sorter::engine::dem {

FeedInlet::FeedInlet(const DemModel& model, FeedInletConfig config)
    : model_(model), config_(std::move(config)), rng_(config_.seed) {
  for (const ClumpShape& s : model_.config().shapes) {
    bounding_radius_.push_back(BoundingRadius(s));
    largest_bounding_radius_ = std::max(largest_bounding_radius_, bounding_radius_.back());
  }
  component_mass_.assign(config_.components.size(), 0.0);
  ChooseNext();
}

void FeedInlet::ChooseNext() {
  // The component furthest behind its share of the fed mass (after adding one particle,
  // every share is within one particle of its target).
  double worst = -1.0;
  const double total = fed_mass_ + 1e-30;
  for (size_t c = 0; c < config_.components.size(); ++c) {
    const double behind = config_.components[c].mass_fraction * total - component_mass_[c];
    const double key = behind / config_.components[c].mass_fraction;
    if (c == 0 || key > worst) {
      worst = key;
      next_component_ = static_cast<int>(c);
    }
  }
  const auto& shapes = config_.components[next_component_].shapes;
  std::uniform_int_distribution<size_t> pick(0, shapes.size() - 1);
  next_shape_ = shapes[pick(rng_)];
}

bool FeedInlet::Place(int shape, const std::vector<Eigen::Vector3d>& centres, const std::vector<double>& radii,
                      NewClump* out) {
  const double r = bounding_radius_[shape];
  const Eigen::Vector3d lo = config_.box.min.array() + r;
  const Eigen::Vector3d hi = config_.box.max.array() - r;
  if ((lo.array() > hi.array()).any()) return false;  // the clump does not fit the box
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int attempt = 0; attempt < config_.max_attempts; ++attempt) {
    const Eigen::Vector3d p(lo.x() + u(rng_) * (hi.x() - lo.x()), lo.y() + u(rng_) * (hi.y() - lo.y()),
                            lo.z() + u(rng_) * (hi.z() - lo.z()));
    bool free = true;
    for (size_t k = 0; k < centres.size() && free; ++k) free = (centres[k] - p).squaredNorm() >= (radii[k] + r) * (radii[k] + r);
    if (!free) continue;
    // A uniformly random rotation (Shoemake's method from three uniforms).
    const double u1 = u(rng_), u2 = 2.0 * std::numbers::pi * u(rng_), u3 = 2.0 * std::numbers::pi * u(rng_);
    const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
    out->shape = shape;
    out->position = p;
    out->velocity = Eigen::Vector3d::Zero();
    out->orientation = Eigen::Quaterniond(a * std::sin(u2), a * std::cos(u2), b * std::sin(u3), b * std::cos(u3));
    out->body_rate = Eigen::Vector3d::Zero();
    return true;
  }
  return false;
}

void FeedInlet::Emit(const DemState& state, std::vector<NewClump>* out) {
  const double target = config_.mass_flow * state.time;
  const auto& shapes = model_.config().shapes;
  if (fed_mass_ + 0.5 * shapes[next_shape_].mass > target) return;

  // Bounding spheres of the clumps that could touch a new one in the box.
  const geometry::Aabb near = config_.box.Inflated(2.0 * largest_bounding_radius_);
  std::vector<Eigen::Vector3d> centres;
  std::vector<double> radii;
  for (size_t c = 0; c < state.size(); ++c) {
    if (!near.Contains(state.position[c])) continue;
    centres.push_back(state.position[c]);
    radii.push_back(bounding_radius_[state.shape[c]]);
  }
  while (fed_mass_ + 0.5 * shapes[next_shape_].mass <= target) {
    NewClump clump;
    if (!Place(next_shape_, centres, radii, &clump)) {
      ++deferred_;
      return;
    }
    centres.push_back(clump.position);
    radii.push_back(bounding_radius_[next_shape_]);
    out->push_back(clump);
    fed_mass_ += shapes[next_shape_].mass;
    component_mass_[next_component_] += shapes[next_shape_].mass;
    ++inserted_;
    ChooseNext();
  }
}

void FeedInlet::SaveState(StateWriter* w) const {
  w->Section("feed_inlet");
  w->Size(config_.components.size());
  w->Rng(rng_);
  w->PodVector(component_mass_);
  w->Pod<int32_t>(next_component_);
  w->Pod<int32_t>(next_shape_);
  w->Pod(fed_mass_);
  w->Pod<int64_t>(inserted_);
  w->Pod<int64_t>(deferred_);
}

EngineError FeedInlet::LoadState(StateReader* r) {
  size_t components = 0;
  std::mt19937_64 rng;
  std::vector<double> component_mass;
  int32_t next_component = 0, next_shape = 0;
  double fed_mass = 0.0;
  int64_t inserted = 0, deferred = 0;
  if (!r->Section("feed_inlet") || !r->Size(&components) || !r->Rng(&rng) || !r->PodVector(&component_mass) ||
      !r->Pod(&next_component) || !r->Pod(&next_shape) || !r->Pod(&fed_mass) || !r->Pod(&inserted) ||
      !r->Pod(&deferred)) {
    return r->error();
  }
  if (components != config_.components.size() || component_mass.size() != components || next_component < 0 ||
      next_component >= static_cast<int32_t>(components) || next_shape < 0 ||
      next_shape >= static_cast<int32_t>(model_.config().shapes.size())) {
    r->Fail("the feed inlet state belongs to another feed");
    return r->error();
  }
  rng_ = rng;
  component_mass_ = std::move(component_mass);
  next_component_ = next_component;
  next_shape_ = next_shape;
  fed_mass_ = fed_mass;
  inserted_ = inserted;
  deferred_ = deferred;
  return EngineError::Ok();
}

}  // namespace sorter::engine::dem

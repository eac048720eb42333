// A sorting run's config as the tests build it: the two built-in materials (brick accept,
// sand-lime brick reject, seed §6.2), the default sorter, a coarser DEM step and a smaller
// optimiser so that each case takes about a second.
#pragma once

#include <gtest/gtest.h>

#include "engine/dem/transport/builtin_clump_libraries.h"
#include "engine/sorting/run/sorting_config.h"

namespace sorter::engine::sorting::testing {

inline SortingMaterial BuiltinMaterial(const std::string& name, const std::string& code, bool reject, double fraction) {
  SortingMaterial m;
  m.name = name;
  m.pair_code = code;
  EXPECT_EQ(dem::LoadBuiltinClumpLibrary(name, &m.library), "");
  m.mass_fraction = fraction;
  m.reject = reject;
  return m;
}

// reject_share: mass fraction of sand-lime brick in the feed.
inline SortingRunConfig TestSortingConfig(double belt_velocity, double reject_share = 0.5) {
  SortingRunConfig c;
  c.geometry.belt_velocity = belt_velocity;
  c.materials = {BuiltinMaterial("brick", "B", false, 1.0 - reject_share),
                 BuiltinMaterial("sand_lime_brick", "SB", true, reject_share)};
  // 20 steps per contact (the engine's floor): the tests check fates, not contact detail.
  c.dem.time_step = 2.5e-5;
  c.arrangement_source = ArrangementSource::kOptimiseAtMeasuredVelocity;
  c.arrangement.accept_x = 0.25;
  c.arrangement.activation_x = 0.03;
  c.arrangement.activation_duration = 5e-3;
  c.adjustment.ga.population = 120;
  c.adjustment.ga.max_generations = 40;
  c.adjustment.threads = 1;
  c.threads = 1;
  return c;
}

// A 4 cm wide belt with a 30 g/s feed: a few dozen particles in 0.8 s, fates after 0.5 s.
inline SortingRunConfig NarrowBeltConfig(double reject_share) {
  SortingRunConfig c = TestSortingConfig(1.5, reject_share);
  c.geometry.belt_width = 0.04;
  c.feed_box = geometry::Aabb{Eigen::Vector3d(-0.64, 0.005, 0.17), Eigen::Vector3d(-0.56, 0.035, 0.30)};
  c.mass_flow = 0.03;
  c.duration = 0.8;
  c.warmup = 0.5;
  return c;
}

}  // namespace sorter::engine::sorting::testing

// The box the DEM world tests fill: five one-sided plates of material "W" (a floor at z = 0
// and four walls of height 2 half) around the origin, half wide in x and y.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/geometry/plate.h"

namespace sorter::engine::dem::test_scenes {

inline std::vector<geometry::Plate> Box(double half) {
  std::vector<geometry::Plate> plates;
  auto add = [&](const Eigen::Vector3d& centre, const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    geometry::WallProperties props;
    props.id = geometry::WallId{static_cast<int>(plates.size())};
    props.name = "box" + std::to_string(plates.size());
    props.material = "W";
    plates.push_back(geometry::MakePlate(centre, u, v, half, half, geometry::PlateSides::kOneSided, props));
  };
  add({0, 0, 0}, {1, 0, 0}, {0, 1, 0});          // floor, normal +z
  add({-half, 0, half}, {0, 1, 0}, {0, 0, 1});   // normal +x
  add({half, 0, half}, {0, 0, 1}, {0, 1, 0});    // normal -x
  add({0, -half, half}, {0, 0, 1}, {1, 0, 0});   // normal +y
  add({0, half, half}, {1, 0, 0}, {0, 0, 1});    // normal -y
  return plates;
}

}  // namespace sorter::engine::dem::test_scenes

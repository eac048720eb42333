// A table of unit directions on which orientation-dependent shape data (the projection
// area A_perp) is tabulated once per template and interpolated at run time (PHYSICS.md §2,
// §4).
//
// The directions are the vertices of an icosphere: an icosahedron whose faces are split
// into four `subdivisions` times, new vertices pushed onto the unit sphere.
//
//     subdivisions   0    1    2     3
//     vertices      12   42  162   642
//     faces         20   80  320  1280
//
// The vertices are nearly uniform (no pole clustering as with a latitude-longitude grid)
// and come in antipodal pairs, which suits A_perp(d) = A_perp(-d). We keep both halves:
// it costs a factor two in precomputation and keeps the lookup free of sign cases.
//
// Interpolation is barycentric on the spherical triangle (face) that the query direction
// passes through: exact at the vertices, continuous everywhere, and the weights are the
// coefficients of the direction in the face's vertex basis, normalised to sum 1. Each
// face stores the inverse of its vertex matrix so that a lookup is one 3x3 product per
// face tried (linear scan; the tables are small).
//
// Only +, *, / and sqrt are used to build the table, so it is bit-identical on every
// IEEE host (the library generator relies on that).
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

namespace sorter::engine {

class DirectionTable {
 public:
  // REQUIRES: 0 <= subdivisions <= 4.
  static DirectionTable Icosphere(int subdivisions);

  int size() const { return static_cast<int>(directions_.size()); }
  const Eigen::Vector3d& direction(int i) const { return directions_[i]; }
  const std::vector<Eigen::Vector3d>& directions() const { return directions_; }
  const std::vector<std::array<int, 3>>& faces() const { return faces_; }

  // The face `d` passes through: its vertex indices and barycentric weights (>= 0, sum 1).
  // REQUIRES: d != 0 (need not be normalised).
  void Locate(const Eigen::Vector3d& d, std::array<int, 3>* vertices,
              Eigen::Vector3d* weights) const;

  // Barycentric interpolation of per-direction `values` at direction d.
  // REQUIRES: values.size() == size(), d != 0.
  double Interpolate(const std::vector<double>& values, const Eigen::Vector3d& d) const;

 private:
  std::vector<Eigen::Vector3d> directions_;
  std::vector<std::array<int, 3>> faces_;
  std::vector<Eigen::Matrix3d> face_inverse_;  // inverse of [v0 v1 v2] per face
};

}  // namespace sorter::engine

// What drag needs of a clump's shape (PHYSICS.md §4), precomputed once per template:
//
//   d_eq        volume-equivalent diameter, (6 V / pi)^(1/3)
//   phi         sphericity: surface of the volume-equivalent sphere / surface of the union
//   A_perp(d)   projection area on the plane normal to direction d
//   phi_perp(d) crosswise sphericity: (pi d_eq^2 / 4) / A_perp(d)
//
// plus the sieve size (smallest dimension, PHYSICS.md §2) used to class the templates.
//
// Surface of the union: each sphere's surface is sampled by a Fibonacci lattice of
// `surface_points_per_sphere` points, and a point counts when it lies inside no other
// sphere (so buried surface is dropped, overlaps counted once). Each replica rotates the
// lattice by a seeded uniformly random rotation, which makes every point uniform on its
// sphere, so the kept fraction is unbiased and the replica spread is an honest error.
//
// A_perp(d): the spheres project to discs on the plane normal to d; the union of discs is
// rasterised on a square pixel grid (`projection_pixels` along the longer side of the
// projected bounds), each replica with a random sub-pixel shift, counting pixel centres
// by scanlines (merged chord intervals per row), as in mass_properties.h.
//
// Smallest dimension: the minimum caliper (Feret) width, min over unit n of
// max_i(o_i.n + r_i) - min_i(o_i.n - r_i), by a scan of a 642-direction icosphere and a
// shrinking-step pattern search from the best few. It uses only IEEE basic operations, so
// it is reproducible bit for bit (the library generator and loader both class by it).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "engine/dem/clump/clump_template.h"
#include "engine/dem/clump/direction_table.h"

namespace sorter::engine {

struct ShapeDataConfig {
  int direction_subdivisions = 2;     // icosphere level of the A_perp table; default 2
                                      // (162 directions, ~17 deg apart); REQUIRES: 0..4
  int projection_pixels = 128;        // pixels along the longer projected side; default 128
  int projection_replicas = 16;       // random pixel shifts per direction; default 16 (fewer
                                      // make the per-direction error itself too noisy to
                                      // trust); 1 = pixel centres, no error estimate
  int surface_points_per_sphere = 2000;  // Fibonacci points per sphere; default 2000
  int surface_replicas = 8;           // random rotations; default 8; 1 = no error estimate
  std::uint64_t seed = 0x5eed'5a9e;   // seeds shifts and rotations; default fixed
};
ShapeDataConfig DefaultShapeDataConfig();

// Projection areas on a direction table, with their standard errors (NaN with 1 replica).
struct ProjectionAreas {
  std::vector<double> area;        // m^2, one per table direction
  std::vector<double> area_error;  // m^2
};
ProjectionAreas ComputeProjectionAreas(const ClumpTemplate& clump, const DirectionTable& table,
                                       int pixels, int replicas, std::uint64_t seed);

// A_perp of one direction (need not be normalised); one replica at pixel centres.
double ProjectionArea(const ClumpTemplate& clump, const Eigen::Vector3d& direction, int pixels);

// Surface area of the union of spheres, m^2, and its standard error.
void ComputeSurfaceArea(const ClumpTemplate& clump, int points_per_sphere, int replicas,
                        std::uint64_t seed, double* area, double* error);

// Minimum caliper width (smallest dimension, sieve size), m.
double SmallestDimension(const ClumpTemplate& clump);

class ShapeData {
 public:
  // `volume` and `volume_error` (m^3) come from ComputeMassProperties, so that both
  // share one estimate. REQUIRES: a valid template, volume > 0.
  static ShapeData Compute(const ClumpTemplate& clump, double volume, double volume_error,
                           const ShapeDataConfig& config);

  double volume() const { return volume_; }                          // m^3
  double equivalent_diameter() const { return d_eq_; }               // m
  double surface_area() const { return surface_; }                   // m^2
  double surface_area_error() const { return surface_error_; }       // m^2
  double sphericity() const { return phi_; }                         // 1
  double sphericity_error() const { return phi_error_; }             // 1
  double smallest_dimension() const { return smallest_; }            // m
  const DirectionTable& directions() const { return table_; }
  const ProjectionAreas& projection_table() const { return projection_; }
  double projection_area_min() const { return area_min_; }           // m^2, over the table
  double projection_area_max() const { return area_max_; }           // m^2, over the table
  double max_relative_projection_error() const { return max_rel_area_error_; }

  // A_perp(d) interpolated on the table, m^2. d need not be normalised; d != 0.
  double ProjectionArea(const Eigen::Vector3d& d) const {
    return table_.Interpolate(projection_.area, d);
  }
  // phi_perp(d) = cross-section of the volume-equivalent sphere / A_perp(d).
  double CrosswiseSphericity(const Eigen::Vector3d& d) const {
    return equivalent_cross_section_ / ProjectionArea(d);
  }

 private:
  double volume_ = 0, d_eq_ = 0, surface_ = 0, surface_error_ = 0, phi_ = 0, phi_error_ = 0;
  double smallest_ = 0, area_min_ = 0, area_max_ = 0, max_rel_area_error_ = 0;
  double equivalent_cross_section_ = 0;
  DirectionTable table_;
  ProjectionAreas projection_;
};

}  // namespace sorter::engine

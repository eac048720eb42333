// Mass properties of a clump: volume, mass, centre of mass and inertia of the UNION of its
// spheres (overlaps counted once), then principal moments and axes (PHYSICS.md §2).
//
// Method: randomly shifted regular lattices (Cranley-Patterson rotation of a voxel grid).
// A cubic lattice of spacing h = (longest side of the bounding box) / cells_per_axis is
// laid over the clump with an offset u drawn uniformly in [0, h)^3; every lattice point
// inside the union carries the weight h^3. For ANY shift distribution that is uniform the
// estimate of each moment integral is unbiased, and `replicas` independent shifts give
// independent estimates, so the spread between them yields an honest standard error of
// their mean. (The error of one lattice estimate of an indicator integral is a
// lattice-point-counting error, roughly O(h^1.5) and erratic; a coarse/fine difference or
// a Richardson extrapolation would not be reliable, the replica spread is.)
//
// Counting is done along scanlines: for each lattice line parallel to x, every sphere
// contributes its chord interval, the intervals are merged, and the lattice points in the
// merged intervals are counted and summed in closed form. Cost is O(lines x spheres), so
// fine lattices are cheap.
//
// Error reporting: every quantity comes with the standard error of the replica mean
// ("1 sigma"). Derived quantities (centre, inertia about it, principal moments) are
// computed per replica and their spread is used likewise. With replicas == 1 the single
// lattice sits at cell centres (no randomness at all) and the errors are NaN: the library
// generator uses that mode, where only values matter.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "engine/dem/clump/clump_template.h"

namespace sorter::engine {

struct MassPropertiesConfig {
  int cells_per_axis = 96;          // lattice cells along the longest bounding-box side;
                                    // default 96; REQUIRES: >= 2
  int replicas = 16;                // independent lattice shifts; default 16; 1 = cell
                                    // centres, no error estimate; REQUIRES: >= 1
  std::uint64_t seed = 0x5eed'c1a5;  // seeds the shifts; default fixed, results repeatable
};
MassPropertiesConfig DefaultMassPropertiesConfig();

struct MassProperties {
  double volume = 0.0;                   // m^3
  double volume_error = 0.0;             // m^3, standard error
  double mass = 0.0;                     // kg = density * volume
  double mass_error = 0.0;               // kg
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();        // m, in the template's frame
  Eigen::Vector3d centre_error = Eigen::Vector3d::Zero();  // m, per component
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();        // kg m^2, about the centre,
                                                            // template axes
  Eigen::Matrix3d inertia_error = Eigen::Matrix3d::Zero();  // kg m^2, per element
  Eigen::Vector3d principal_moments = Eigen::Vector3d::Zero();  // kg m^2, ascending
  Eigen::Vector3d principal_moments_error = Eigen::Vector3d::Zero();  // kg m^2
  // Columns are the principal axes (template frame) in the order of principal_moments;
  // a proper rotation (det = +1), so body = axes^T (template - centre).
  Eigen::Matrix3d principal_axes = Eigen::Matrix3d::Identity();
};

// REQUIRES: ValidateClumpTemplate(clump) is empty, density > 0.
MassProperties ComputeMassProperties(const ClumpTemplate& clump, double density,
                                     const MassPropertiesConfig& config);

// The same clump re-expressed in its principal body frame: the centre of mass at the
// origin and the axes along principal_axes (so the inertia tensor there is diagonal,
// ascending). Names and material are kept.
ClumpTemplate ToPrincipalFrame(const ClumpTemplate& clump, const MassProperties& props);

}  // namespace sorter::engine

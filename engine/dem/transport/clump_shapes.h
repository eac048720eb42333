// Clump templates -> the shapes a DemModel simulates: mass properties of the union of
// spheres (mass_properties.h), re-expressed in the principal body frame.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "engine/dem/clump/clump_template.h"
#include "engine/dem/world/dem_model.h"

namespace sorter::engine::dem {

// The shape of `clump` with `density` and material index `material`. A single sphere is
// exact (no sampling error for validation cases); otherwise the mass properties use the
// default lattice (96 cells, 16 shifted replicas), whose relative sampling error of the
// mass is ~1e-4 (tests/engine/dem/clump), far below the spread between templates.
// *body_to_given, when asked for, rotates the principal body frame into the template's.
ClumpShape ShapeFromTemplate(const ClumpTemplate& clump, double density, int material,
                             Eigen::Quaterniond* body_to_given = nullptr);

// The radius of the smallest sphere about the centre of mass that holds the clump.
double BoundingRadius(const ClumpShape& shape);

}  // namespace sorter::engine::dem

// Clump templates -> the shapes a DemModel simulates: mass properties of the union of
// spheres (mass_properties.h), re-expressed in the principal body frame.
#pragma once

#include <string>
#include <vector>

#include "engine/dem/clump/clump_template.h"
#include "engine/dem/world/dem_model.h"

namespace sorter::engine::dem {

// One shape per template, of `density` and material index `material`. The mass
// properties use the default lattice (96 cells, 16 shifted replicas): the relative
// sampling error of the mass is ~1e-4 (tests/engine/dem/clump), far below the spread
// between templates.
ClumpShape ShapeFromTemplate(const ClumpTemplate& clump, double density, int material);

// The radius of the smallest sphere about the centre of mass that holds the clump.
double BoundingRadius(const ClumpShape& shape);

}  // namespace sorter::engine::dem

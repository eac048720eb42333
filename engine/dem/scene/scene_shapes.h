// Particle types of a scene: clumps given as spheres or taken from a built-in library,
// turned into the world's ClumpShape (principal frame centred at the centre of mass).
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "engine/dem/clump/clump_template.h"
#include "engine/dem/world/dem_model.h"

namespace sorter::engine::dem {

// "<library>:<template>", e.g. "brick:brick_c0_s0". Empty on success; otherwise a message
// naming the unknown library (listing the built-in ones) or template.
std::string ResolveLibraryTemplate(const std::string& reference, ClumpTemplate* out, double* library_density);

// The shape as the world needs it, and the rotation from the world's body frame (the
// principal frame) to the frame the spheres were given in. A single sphere is exact; a
// clump's mass properties come from ComputeMassProperties (mass_properties.h).
// REQUIRES: ValidateClumpTemplate(spheres) is empty and density > 0.
ClumpShape MakeClumpShape(const ClumpTemplate& spheres, double density, int material,
                          Eigen::Quaterniond* body_to_given);

}  // namespace sorter::engine::dem

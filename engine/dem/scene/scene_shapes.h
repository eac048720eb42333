// Particle types of a scene taken from a built-in clump library by name; the shape itself
// is made by ShapeFromTemplate (engine/dem/transport/clump_shapes.h).
#pragma once

#include <string>

#include "engine/dem/clump/clump_template.h"
#include "engine/dem/world/dem_model.h"

namespace sorter::engine::dem {

// "<library>:<template>", e.g. "brick:brick_c0_s0". Empty on success; otherwise a message
// naming the unknown library (listing the built-in ones) or template.
std::string ResolveLibraryTemplate(const std::string& reference, ClumpTemplate* out, double* library_density);

}  // namespace sorter::engine::dem

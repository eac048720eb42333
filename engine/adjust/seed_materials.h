// The two materials of the seed study (seed §3.2, Tab. 3), for tests, benchmarks and as
// the reference the scenario file scenarios/seed_adjustment.json mirrors.
#pragma once

#include <vector>

#include "engine/adjust/representative_particles.h"

namespace sorter::engine {

std::vector<MaterialSpec> SeedMaterials();

}  // namespace sorter::engine

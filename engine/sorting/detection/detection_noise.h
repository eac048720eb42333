// Optional detection errors (PHYSICS.md §5): detection is perfect by default, as the seed
// assumes; this option adds position noise to the measured centroid and classification
// errors.
//
// Our choices:
// - The centroid error is Gaussian, independent in x and y, with the same standard
//   deviation; the measured y-extent is left exact (the seed names only position noise).
// - Each measurement is misclassified independently with misclassification_rate: a camera
//   classifies every frame anew, so a tracker's majority vote over its frames lowers the
//   class error below the line scan's single look.
// - The random numbers are drawn from the raw std::mt19937_64 output (whose sequence the
//   C++ standard fixes) with our own uniform and Box-Muller transforms, not the standard
//   distributions (whose algorithms differ between standard libraries), so a seed gives the
//   same noise on every worker host.
#pragma once

#include <cstdint>
#include <random>

#include "engine/core/engine_error.h"
#include "engine/sorting/detection/detection_types.h"

namespace sorter::engine::sorting {

struct DetectionNoise {
  double position_sigma = 0.0;         // m, >= 0: sd of the centroid error in x and in y.
                                       // Default 0 (perfect detection)
  double misclassification_rate = 0.0; // in [0, 1]: probability that a measurement's class
                                       // is flipped. Default 0
  uint64_t seed = 1;                   // seeds the std::mt19937_64 the caller passes in
};

// Names the first field out of range ("sorting.detection_noise.<field>: ...").
EngineError ValidateDetectionNoise(const DetectionNoise& noise);

// Perturbs *m in place. Draws two normals (x, y) when position_sigma > 0 and one uniform
// for the class when misclassification_rate > 0, nothing otherwise, so perfect detection
// leaves the generator untouched.
void ApplyNoise(const DetectionNoise& noise, Measurement* m, std::mt19937_64* rng);

// Uniform in [0, 1) from one draw (53 random bits), and a standard normal from two draws
// (Box-Muller, one value per call). Exposed for tests of the noise itself.
double UnitUniform(std::mt19937_64* rng);
double StandardNormal(std::mt19937_64* rng);

}  // namespace sorter::engine::sorting

#include "engine/sorting/detection/detection_noise.h"

#include <cmath>
#include <numbers>

namespace sorter::engine::sorting {

EngineError ValidateDetectionNoise(const DetectionNoise& noise) {
  if (!(noise.position_sigma >= 0.0)) {
    return EngineError::Invalid("sorting.detection_noise.position_sigma: must be >= 0");
  }
  if (!(noise.misclassification_rate >= 0.0 && noise.misclassification_rate <= 1.0)) {
    return EngineError::Invalid("sorting.detection_noise.misclassification_rate: must be in [0, 1]");
  }
  return EngineError::Ok();
}

double UnitUniform(std::mt19937_64* rng) {
  return static_cast<double>((*rng)() >> 11) * 0x1.0p-53;
}

double StandardNormal(std::mt19937_64* rng) {
  const double u1 = 1.0 - UnitUniform(rng);  // in (0, 1]: log stays finite
  const double u2 = UnitUniform(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

void ApplyNoise(const DetectionNoise& noise, Measurement* m, std::mt19937_64* rng) {
  if (noise.position_sigma > 0.0) {
    m->x += noise.position_sigma * StandardNormal(rng);
    m->y += noise.position_sigma * StandardNormal(rng);
  }
  if (noise.misclassification_rate > 0.0 && UnitUniform(rng) < noise.misclassification_rate) {
    m->reject = !m->reject;
  }
}

}  // namespace sorter::engine::sorting

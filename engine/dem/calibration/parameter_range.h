// The contact parameters a calibration varies, named by material pair (seed Tab. 1), and
// the ranges it varies them over: for sensitivity sweeps (how much a parameter moves a
// measured value, seed A.1's first step) and for the fits of each stage.
#pragma once

#include <string>
#include <vector>

#include "engine/core/engine_error.h"
#include "engine/dem/contact/material_pairs.h"

namespace sorter::engine::dem {

enum class PairField { kRestitution, kSlidingFriction, kRollingFriction };
const char* PairFieldName(PairField field);  // "restitution", "sliding_friction", "rolling_friction"

struct PairParameter {
  std::string a, b;  // material codes, unordered
  PairField field = PairField::kSlidingFriction;
};

// Values lo, ..., hi in `points` equal steps (one point: lo).
struct ParameterRange {
  PairParameter parameter;
  double lo = 0.0;
  double hi = 0.0;
  int points = 3;  // >= 1
};

// InvalidConfig naming `field` when the range is empty (hi < lo, or hi == lo with more
// than one point), has no points, or leaves the parameter's physical range: COR in
// (0, 1], friction coefficients in [0, 10].
EngineError ValidateRange(const ParameterRange& range, const std::string& field);

std::vector<double> RangeValues(const ParameterRange& range);

// Sets one value of the pair (a, b), which must be in the table already.
EngineError SetPairParameter(const PairParameter& parameter, double value, MaterialPairTable* table);

// Spearman's rank correlation of y with x (ties get their mean rank); 0 when either
// is constant. REQUIRES: equal sizes >= 2.
double RankCorrelation(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace sorter::engine::dem

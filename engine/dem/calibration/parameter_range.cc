#include "engine/dem/calibration/parameter_range.h"
#include "engine/core/format.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace sorter::engine::dem {
namespace {

std::vector<double> Ranks(const std::vector<double>& v) {
  std::vector<size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t i, size_t j) { return v[i] < v[j]; });
  std::vector<double> rank(v.size());
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    const double mean = 0.5 * static_cast<double>(i + j) + 1.0;
    for (size_t k = i; k <= j; ++k) rank[order[k]] = mean;
    i = j + 1;
  }
  return rank;
}

}  // namespace

const char* PairFieldName(PairField field) {
  switch (field) {
    case PairField::kRestitution: return "restitution";
    case PairField::kSlidingFriction: return "sliding_friction";
    case PairField::kRollingFriction: return "rolling_friction";
  }
  return "?";
}

EngineError ValidateRange(const ParameterRange& r, const std::string& field) {
  const std::string name =
      field + " (" + r.parameter.a + ", " + r.parameter.b + ")." + PairFieldName(r.parameter.field);
  if (r.points < 1) return EngineError::Invalid(name + ".points: must be >= 1");
  if (!(std::isfinite(r.lo) && std::isfinite(r.hi)))
    return EngineError::Invalid(name + ": lo and hi must be finite");
  if (r.hi < r.lo || (r.hi == r.lo && r.points > 1))
    return EngineError::Invalid(Format("%s: the range [%g, %g] is empty", name.c_str(), r.lo, r.hi));
  if (r.parameter.field == PairField::kRestitution) {
    if (!(r.lo > 0.0 && r.hi <= 1.0)) return EngineError::Invalid(name + ": must lie in (0, 1]");
  } else if (!(r.lo >= 0.0 && r.hi <= 10.0)) {
    return EngineError::Invalid(name + ": must lie in [0, 10]");
  }
  return EngineError::Ok();
}

std::vector<double> RangeValues(const ParameterRange& r) {
  std::vector<double> v;
  for (int k = 0; k < r.points; ++k) {
    v.push_back(r.points == 1 ? r.lo : r.lo + (r.hi - r.lo) * k / (r.points - 1));
  }
  return v;
}

EngineError SetPairParameter(const PairParameter& p, double value, MaterialPairTable* table) {
  MaterialPairValues v;
  if (EngineError e = table->Lookup(p.a, p.b, &v); !e.ok()) return e;
  switch (p.field) {
    case PairField::kRestitution: v.restitution = value; break;
    case PairField::kSlidingFriction: v.sliding_friction = value; break;
    case PairField::kRollingFriction: v.rolling_friction = value; break;
  }
  table->Set(p.a, p.b, v);
  return EngineError::Ok();
}

double RankCorrelation(const std::vector<double>& x, const std::vector<double>& y) {
  assert(x.size() == y.size() && x.size() >= 2);
  const std::vector<double> rx = Ranks(x), ry = Ranks(y);
  const double n = static_cast<double>(x.size());
  const double mean = 0.5 * (n + 1.0);
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    sxy += (rx[i] - mean) * (ry[i] - mean);
    sxx += (rx[i] - mean) * (rx[i] - mean);
    syy += (ry[i] - mean) * (ry[i] - mean);
  }
  if (!(sxx > 0.0 && syy > 0.0)) return 0.0;
  return sxy / std::sqrt(sxx * syy);
}

}  // namespace sorter::engine::dem

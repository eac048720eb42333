#include "engine/sorting/rates/sorting_rates.h"

#include <limits>

namespace sorter::engine::sorting {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Ratio(double numerator, double denominator) { return denominator > 0.0 ? numerator / denominator : kNaN; }

RateEstimate Estimate(long long count, long long total) {
  RateEstimate r;
  r.count = count;
  r.total = total;
  r.rate = Ratio(static_cast<double>(count), static_cast<double>(total));
  r.ci95 = WilsonInterval(count, total);
  return r;
}

ClassRates RatesOf(const FateTally& t, ParticleClass cls) {
  const Fate right = cls == ParticleClass::kReject ? Fate::kRejectContainer : Fate::kAcceptContainer;
  const Fate wrong = cls == ParticleClass::kReject ? Fate::kAcceptContainer : Fate::kRejectContainer;
  ClassRates r;
  r.with_fate = t.Count(cls, right) + t.Count(cls, wrong) + t.Count(cls, Fate::kLost);
  r.in_flight = t.Count(cls, Fate::kInFlight);
  r.right_container = Estimate(t.Count(cls, right), r.with_fate);
  r.wrong_container = Estimate(t.Count(cls, wrong), r.with_fate);
  r.lost = Estimate(t.Count(cls, Fate::kLost), r.with_fate);
  r.mass_with_fate = t.Mass(cls, right) + t.Mass(cls, wrong) + t.Mass(cls, Fate::kLost);
  r.mass_in_flight = t.Mass(cls, Fate::kInFlight);
  r.mass_recovery = Ratio(t.Mass(cls, right), r.mass_with_fate);
  return r;
}

ContainerContent ContentOf(const FateTally& t, Fate container, ParticleClass own) {
  const ParticleClass other = own == ParticleClass::kReject ? ParticleClass::kAccept : ParticleClass::kReject;
  ContainerContent c;
  c.own_class_count = t.Count(own, container);
  c.count = c.own_class_count + t.Count(other, container);
  c.own_class_mass = t.Mass(own, container);
  c.mass = c.own_class_mass + t.Mass(other, container);
  c.purity = Ratio(c.own_class_mass, c.mass);
  return c;
}

bool ClassWithinTarget(const ClassRates& c, double target_width, long long min_fates) {
  if (c.with_fate == 0) return true;
  return c.with_fate >= min_fates && c.right_container.ci95.width() <= target_width;
}

}  // namespace

SortingRates ComputeSortingRates(const FateTally& tally) {
  SortingRates r;
  r.reject = RatesOf(tally, ParticleClass::kReject);
  r.accept = RatesOf(tally, ParticleClass::kAccept);
  r.reject_container = ContentOf(tally, Fate::kRejectContainer, ParticleClass::kReject);
  r.accept_container = ContentOf(tally, Fate::kAcceptContainer, ParticleClass::kAccept);
  return r;
}

bool RatesWithinTarget(const SortingRates& rates, double target_width, long long min_fates) {
  if (rates.reject.with_fate == 0 && rates.accept.with_fate == 0) return false;
  return ClassWithinTarget(rates.reject, target_width, min_fates) &&
         ClassWithinTarget(rates.accept, target_width, min_fates);
}

}  // namespace sorter::engine::sorting

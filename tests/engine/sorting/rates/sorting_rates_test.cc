// Rates on hand-made fate lists: TNR/TPR and the wrong/lost shares by hand, shares summing
// to 1, in-flight excluded, the intervals, mass recovery and purity by hand, and NaN (no
// crash) for empty classes and containers.
#include "engine/sorting/rates/sorting_rates.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sorter::engine::sorting {
namespace {

// Appends n particles of one class and fate, each of mass m (kg), with fresh ids.
void Add(FateCounter* counter, uint32_t* next_id, int n, ParticleClass cls, Fate fate, double m) {
  for (int i = 0; i < n; ++i) ASSERT_TRUE(counter->Record((*next_id)++, cls, fate, m, 1.0).ok());
}

TEST(SortingRates, CountRatesOnAHandMadeFateList) {
  FateCounter c;
  uint32_t id = 0;
  // Reject: 7 right, 2 wrong, 1 lost, 3 in flight. Accept: 5 right, 1 wrong, 0 lost.
  Add(&c, &id, 7, ParticleClass::kReject, Fate::kRejectContainer, 1e-3);
  Add(&c, &id, 2, ParticleClass::kReject, Fate::kAcceptContainer, 1e-3);
  Add(&c, &id, 1, ParticleClass::kReject, Fate::kLost, 1e-3);
  Add(&c, &id, 3, ParticleClass::kReject, Fate::kInFlight, 1e-3);
  Add(&c, &id, 5, ParticleClass::kAccept, Fate::kAcceptContainer, 1e-3);
  Add(&c, &id, 1, ParticleClass::kAccept, Fate::kRejectContainer, 1e-3);
  const SortingRates r = ComputeSortingRates(c.tally());

  EXPECT_EQ(r.reject.with_fate, 10);  // in flight excluded
  EXPECT_EQ(r.reject.in_flight, 3);
  EXPECT_DOUBLE_EQ(r.tnr(), 0.7);
  EXPECT_DOUBLE_EQ(r.reject.wrong_container.rate, 0.2);
  EXPECT_DOUBLE_EQ(r.reject.lost.rate, 0.1);
  EXPECT_EQ(r.reject.right_container.count, 7);
  EXPECT_EQ(r.reject.right_container.total, 10);

  EXPECT_EQ(r.accept.with_fate, 6);
  EXPECT_DOUBLE_EQ(r.tpr(), 5.0 / 6.0);
  EXPECT_DOUBLE_EQ(r.accept.wrong_container.rate, 1.0 / 6.0);
  EXPECT_EQ(r.accept.lost.rate, 0.0);
  EXPECT_EQ(r.accept.lost.ci95.lower, 0.0);
  EXPECT_NEAR(r.accept.lost.ci95.upper, 0.3903, 1e-4);  // 0/6: z^2 / (6 + z^2)

  for (const ClassRates* k : {&r.reject, &r.accept})
    EXPECT_NEAR(k->right_container.rate + k->wrong_container.rate + k->lost.rate, 1.0, 1e-15);

  // Each share's interval is the Wilson interval of its own count.
  const ProportionInterval w = WilsonInterval(7, 10);
  EXPECT_EQ(r.reject.right_container.ci95.lower, w.lower);
  EXPECT_EQ(r.reject.right_container.ci95.upper, w.upper);
  EXPECT_EQ(r.reject.lost.ci95.upper, WilsonInterval(1, 10).upper);

  EXPECT_EQ(r.reject_container.count, 8);
  EXPECT_EQ(r.reject_container.own_class_count, 7);
  EXPECT_EQ(r.accept_container.count, 7);
  EXPECT_EQ(r.accept_container.own_class_count, 5);
}

TEST(SortingRates, MassRecoveryAndPurityByHand) {
  FateCounter c;
  uint32_t id = 0;
  Add(&c, &id, 1, ParticleClass::kReject, Fate::kRejectContainer, 0.002);
  Add(&c, &id, 1, ParticleClass::kReject, Fate::kRejectContainer, 0.003);
  Add(&c, &id, 1, ParticleClass::kReject, Fate::kAcceptContainer, 0.001);
  Add(&c, &id, 1, ParticleClass::kReject, Fate::kLost, 0.004);
  Add(&c, &id, 1, ParticleClass::kReject, Fate::kInFlight, 0.050);  // must not count
  Add(&c, &id, 2, ParticleClass::kAccept, Fate::kAcceptContainer, 0.005);
  Add(&c, &id, 1, ParticleClass::kAccept, Fate::kRejectContainer, 0.002);
  const SortingRates r = ComputeSortingRates(c.tally());
  // Reject: 0.005 of 0.010 kg in the reject container. Accept: 0.010 of 0.012 kg.
  EXPECT_NEAR(r.reject.mass_with_fate, 0.010, 1e-15);
  EXPECT_NEAR(r.reject.mass_in_flight, 0.050, 1e-15);
  EXPECT_NEAR(r.reject.mass_recovery, 0.5, 1e-12);
  EXPECT_NEAR(r.accept.mass_recovery, 10.0 / 12.0, 1e-12);
  // Reject container: 0.005 reject + 0.002 accept. Accept container: 0.010 accept + 0.001 reject.
  EXPECT_NEAR(r.reject_container.mass, 0.007, 1e-15);
  EXPECT_NEAR(r.reject_container.purity, 5.0 / 7.0, 1e-12);
  EXPECT_NEAR(r.accept_container.purity, 10.0 / 11.0, 1e-12);
  // The count-based TNR differs from the mass recovery here (2/4 against 0.5 by chance,
  // and the accept side 2/3 against 0.833): the two are reported side by side.
  EXPECT_DOUBLE_EQ(r.tnr(), 0.5);
  EXPECT_DOUBLE_EQ(r.tpr(), 2.0 / 3.0);
}

TEST(SortingRates, EmptyClassesAndContainersGiveNaN) {
  const SortingRates none = ComputeSortingRates(FateTally{});
  EXPECT_TRUE(std::isnan(none.tnr()));
  EXPECT_TRUE(std::isnan(none.tpr()));
  EXPECT_TRUE(std::isnan(none.reject.lost.rate));
  EXPECT_TRUE(std::isnan(none.reject.right_container.ci95.lower));
  EXPECT_TRUE(std::isnan(none.accept.mass_recovery));
  EXPECT_TRUE(std::isnan(none.reject_container.purity));
  EXPECT_TRUE(std::isnan(none.accept_container.purity));

  // Accept particles only, all passing: the reject side and the reject container stay NaN,
  // and in-flight particles alone do not make a class present.
  FateCounter c;
  uint32_t id = 0;
  Add(&c, &id, 4, ParticleClass::kAccept, Fate::kAcceptContainer, 1e-3);
  Add(&c, &id, 2, ParticleClass::kReject, Fate::kInFlight, 1e-3);
  const SortingRates r = ComputeSortingRates(c.tally());
  EXPECT_EQ(r.tpr(), 1.0);
  EXPECT_EQ(r.accept_container.purity, 1.0);
  EXPECT_EQ(r.reject.with_fate, 0);
  EXPECT_EQ(r.reject.in_flight, 2);
  EXPECT_TRUE(std::isnan(r.tnr()));
  EXPECT_TRUE(std::isnan(r.reject.mass_recovery));
  EXPECT_TRUE(std::isnan(r.reject_container.purity));
}

TEST(SortingRates, WithinTargetNeedsEveryPresentClassNarrowAndCounted) {
  FateCounter c;
  uint32_t id = 0;
  EXPECT_FALSE(RatesWithinTarget(ComputeSortingRates(c.tally()), 1.0, 10));  // nothing yet
  Add(&c, &id, 10, ParticleClass::kReject, Fate::kRejectContainer, 1e-3);   // 10/10: width 0.2775
  EXPECT_TRUE(RatesWithinTarget(ComputeSortingRates(c.tally()), 0.28, 10));
  EXPECT_FALSE(RatesWithinTarget(ComputeSortingRates(c.tally()), 0.27, 10));
  EXPECT_FALSE(RatesWithinTarget(ComputeSortingRates(c.tally()), 0.28, 11));  // too few fates
  Add(&c, &id, 3, ParticleClass::kAccept, Fate::kAcceptContainer, 1e-3);     // present, too few
  EXPECT_FALSE(RatesWithinTarget(ComputeSortingRates(c.tally()), 0.28, 10));
  EXPECT_TRUE(RatesWithinTarget(ComputeSortingRates(c.tally()), 0.60, 3));    // 3/3: width 0.5615
}

}  // namespace
}  // namespace sorter::engine::sorting

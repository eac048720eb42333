// Expansion of a sweep into its points (server/sweep_expansion.h): order, count, the
// values each child gets, and the SplitMix64 seeds.
#include "scenario/run_kinds.h"
#include "scenario/sweep_expansion.h"

#include <gtest/gtest.h>

#include <google/protobuf/util/message_differencer.h>

#include <set>
#include <string>
#include <vector>

namespace sorter::server {
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)
namespace {

using google::protobuf::util::MessageDifferencer;

v1::TransportFeed Feed(const std::string& material, double fraction) {
  v1::TransportFeed f;
  f.set_material(material);
  f.set_mass_fraction(fraction);
  return f;
}

// 2 velocities × (no mass flows: the base's) × 3 mixtures × 2 models × 2 valve modes.
v1::Scenario GridScenario() {
  v1::Scenario s;
  s.set_name("grid");
  s.set_seed(1234567);
  s.add_materials()->set_name("a");
  s.add_materials()->set_name("b");
  s.mutable_sorting()->set_model(v1::SORTING_MODEL_TRACKING);
  s.mutable_sorting()->set_valve_mode(v1::VALVE_MODE_INSTANTANEOUS);
  s.mutable_sorting()->set_open_lag(0.004);
  v1::SweepRun* w = s.mutable_sweep();
  w->mutable_base()->set_mass_flow(0.2);
  w->mutable_base()->set_duration(0.5);
  *w->mutable_base()->add_feed() = Feed("a", 1.0);
  for (double v : {0.9, 1.3}) w->add_belt_velocities(v);
  const char* labels[] = {"0:100", "20:80", "100:0"};
  const double reject[] = {0.0, 0.2, 1.0};
  for (int i = 0; i < 3; ++i) {
    v1::SweepMixture* m = w->add_mixtures();
    m->set_label(labels[i]);
    if (reject[i] > 0) *m->add_feed() = Feed("b", reject[i]);
    if (reject[i] < 1) *m->add_feed() = Feed("a", 1 - reject[i]);
  }
  w->add_models(v1::SORTING_MODEL_LINE_SCAN);
  w->add_models(v1::SORTING_MODEL_IDEAL_CONSTANT_VELOCITY);
  w->add_valve_modes(v1::VALVE_MODE_INSTANTANEOUS);
  w->add_valve_modes(v1::VALVE_MODE_LAGGED);
  return s;
}

TEST(SweepExpansion, CountIsTheProductWithEmptyAxesCountingOne) {
  const v1::Scenario s = GridScenario();
  const SweepAxes axes = AxesOf(s.sweep());
  EXPECT_EQ(axes.Points(), 24u);
  EXPECT_EQ(axes.ToString(), "belt_velocities 2 × mass_flows 1 × mixtures 3 × models 2 × valve_modes 2");
  EXPECT_EQ(ExpandSweepPoints(s).size(), 24u);

  v1::SweepRun big;
  for (int i = 0; i < 1000; ++i) {
    big.add_belt_velocities(1);
    big.add_mass_flows(0.1);
    big.add_models(v1::SORTING_MODEL_TRACKING);
    big.add_valve_modes(v1::VALVE_MODE_LAGGED);
    big.add_mixtures();
  }
  EXPECT_EQ(AxesOf(big).Points(), 1'000'000'000'000'000ull) << "five full axes, exact in 64 bits";
}

TEST(SweepExpansion, OrderIsRowMajorWithValveModesFastest) {
  const v1::Scenario s = GridScenario();
  const std::vector<SweepPoint> points = ExpandSweepPoints(s);
  ASSERT_EQ(points.size(), 24u);
  const double velocities[] = {0.9, 1.3};
  const char* mixtures[] = {"0:100", "20:80", "100:0"};
  const v1::SortingModel models[] = {v1::SORTING_MODEL_LINE_SCAN, v1::SORTING_MODEL_IDEAL_CONSTANT_VELOCITY};
  const v1::ValveMode valves[] = {v1::VALVE_MODE_INSTANTANEOUS, v1::VALVE_MODE_LAGGED};
  for (int i = 0; i < 24; ++i) {
    // i = (((v·M + m)·X + x)·D + d)·L + l with M = 1, X = 3, D = 2, L = 2.
    const int l = i % 2, d = (i / 2) % 2, x = (i / 4) % 3, v = i / 12;
    const SweepPoint& p = points[static_cast<size_t>(i)];
    EXPECT_EQ(p.index, i);
    EXPECT_EQ(p.belt_velocity, velocities[v]) << i;
    EXPECT_EQ(p.mass_flow, 0.2) << "empty axis: the base's value";
    EXPECT_EQ(p.mixture, mixtures[x]) << i;
    EXPECT_EQ(p.mixture_index, x) << i;
    EXPECT_EQ(p.model, models[d]) << i;
    EXPECT_EQ(p.valve_mode, valves[l]) << i;
  }
  EXPECT_EQ(DescribeSweepPoint(points[5]), "v=0.9 m/s, 0.2 kg/s, 20:80, line_scan, lagged");
}

TEST(SweepExpansion, SeedsAreSplitMix64OfTheScenarioSeed) {
  const std::vector<SweepPoint> points = ExpandSweepPoints(GridScenario());
  // The published SplitMix64 sequence for seed 1234567 (Vigna's splitmix64.c).
  const uint64_t reference[] = {6457827717110365317ull, 3203168211198807973ull, 9817491932198370423ull,
                                4593380528125082431ull, 16408922859458223821ull};
  for (int i = 0; i < 5; ++i) EXPECT_EQ(points[static_cast<size_t>(i)].seed, reference[i]) << i;
  for (int i = 0; i < 24; ++i) EXPECT_EQ(points[static_cast<size_t>(i)].seed, SweepChildSeed(1234567, i));

  v1::Scenario unseeded = GridScenario();
  unseeded.clear_seed();
  EXPECT_EQ(ExpandSweepPoints(unseeded)[0].seed, 10451216379200822465ull) << "SplitMix64(1): the default seed";

  std::set<uint64_t> distinct;
  for (uint64_t i = 0; i < 10000; ++i) distinct.insert(SweepChildSeed(42, i));
  EXPECT_EQ(distinct.size(), 10000u);
}

TEST(SweepExpansion, ChildScenarioIsTheBaseWithThePointApplied) {
  const v1::Scenario s = GridScenario();
  const std::vector<SweepPoint> points = ExpandSweepPoints(s);
  const SweepPoint& p = points[23];  // 1.3 m/s, "100:0", ICV, lagged
  const v1::Scenario child = SweepChildScenario(s, p);
  ASSERT_EQ(child.run_case(), v1::Scenario::kSortingRun);
  const v1::SortingRun& run = child.sorting_run();
  EXPECT_EQ(run.belt_velocity(), 1.3);
  EXPECT_EQ(run.mass_flow(), 0.2);
  EXPECT_EQ(run.duration(), 0.5);
  ASSERT_EQ(run.feed_size(), 1) << "the mixture replaces the base's feed";
  EXPECT_EQ(run.feed(0).material(), "b");
  EXPECT_EQ(run.feed(0).mass_fraction(), 1.0);
  EXPECT_EQ(child.sorting().model(), v1::SORTING_MODEL_IDEAL_CONSTANT_VELOCITY);
  EXPECT_EQ(child.sorting().valve_mode(), v1::VALVE_MODE_LAGGED);
  EXPECT_EQ(child.sorting().open_lag(), 0.004);
  EXPECT_EQ(child.seed(), p.seed);
  EXPECT_EQ(child.name(), "grid");
  EXPECT_TRUE(MessageDifferencer::Equals(child.materials(0), s.materials(0)));
}

TEST(SweepExpansion, EmptyAxesLeaveTheBaseUntouched) {
  v1::Scenario s;
  s.mutable_sorting()->set_valve_mode(v1::VALVE_MODE_LAGGED);
  v1::SweepRun* w = s.mutable_sweep();
  *w->mutable_base()->add_feed() = Feed("a", 1.0);
  w->add_models(v1::SORTING_MODEL_LINE_SCAN);
  w->add_models(v1::SORTING_MODEL_TRACKING);
  const std::vector<SweepPoint> points = ExpandSweepPoints(s);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[1].belt_velocity, DefaultSortingBeltVelocity()) << "absent in the base: the documented default";
  EXPECT_EQ(points[1].mass_flow, DefaultSortingMassFlow());
  EXPECT_EQ(points[1].mixture, "");
  EXPECT_EQ(points[1].mixture_index, -1);
  EXPECT_EQ(points[1].valve_mode, v1::VALVE_MODE_LAGGED);
  const v1::Scenario child = SweepChildScenario(s, points[1]);
  EXPECT_FALSE(child.sorting_run().has_belt_velocity()) << "the child keeps the field absent";
  EXPECT_FALSE(child.sorting_run().has_mass_flow());
  ASSERT_EQ(child.sorting_run().feed_size(), 1);
  EXPECT_EQ(child.sorting_run().feed(0).material(), "a");
  EXPECT_EQ(child.sorting().model(), v1::SORTING_MODEL_TRACKING);
  EXPECT_EQ(child.sorting().valve_mode(), v1::VALVE_MODE_LAGGED);
  EXPECT_EQ(DescribeSweepPoint(points[0]), "v=1.1 m/s, 0.1 kg/s, line_scan, lagged");
}

TEST(SweepExpansion, RowNamesAreTheEnginesNames) {
  EXPECT_EQ(SortingModelRowName(v1::SORTING_MODEL_LINE_SCAN), "line_scan");
  EXPECT_EQ(SortingModelRowName(v1::SORTING_MODEL_TRACKING), "tracking");
  EXPECT_EQ(SortingModelRowName(v1::SORTING_MODEL_IDEAL_CONSTANT_VELOCITY), "ideal_constant_velocity");
  EXPECT_EQ(SortingModelRowName(v1::SORTING_MODEL_UNSPECIFIED), "tracking");
  EXPECT_EQ(ValveModeRowName(v1::VALVE_MODE_INSTANTANEOUS), "instantaneous");
  EXPECT_EQ(ValveModeRowName(v1::VALVE_MODE_LAGGED), "lagged");
  EXPECT_EQ(ValveModeRowName(v1::VALVE_MODE_UNSPECIFIED), "instantaneous");
}

}  // namespace
}  // namespace sorter::server

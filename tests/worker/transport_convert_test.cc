// Scenario <-> TransportStudyConfig and engine result -> TransportResult.
#include "scenario/run_kinds.h"
#include "scenario/transport_convert.h"

#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "worker/transport_result_convert.h"

namespace sorter::worker {
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)
namespace {

v1::Scenario LoadScenario(const std::string& name) {
  std::ifstream in(std::string(SORTER_SCENARIO_DIR) + "/" + name);
  std::stringstream text;
  text << in.rdbuf();
  v1::Scenario s;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(text.str(), &s).ok()) << name;
  return s;
}

v1::Scenario Minimal() {
  v1::Scenario s;
  for (const char* name : {"brick", "sand_lime_brick"}) s.add_materials()->set_name(name);
  s.mutable_transport();
  return s;
}

TEST(TransportConvert, AbsentFieldsTakeTheEngineDefaults) {
  engine::dem::TransportStudyConfig c;
  std::string error;
  ASSERT_TRUE(ToTransportStudyConfig(Minimal(), &c, &error)) << error;
  const engine::dem::TransportStudyConfig d;
  EXPECT_EQ(c.belt_velocities, d.belt_velocities);
  EXPECT_EQ(c.mass_flows, d.mass_flows);
  EXPECT_EQ(c.duration, d.duration);
  EXPECT_EQ(c.warmup, d.warmup);
  EXPECT_EQ(c.feed_box.min, d.feed_box.min);
  EXPECT_EQ(c.feed_box.max, d.feed_box.max);
  EXPECT_EQ(c.geometry.belt_length, d.geometry.belt_length);
  EXPECT_EQ(c.geometry.chute_lower_edge_x, d.geometry.chute_lower_edge_x);
  EXPECT_EQ(c.dem.time_step, d.dem.time_step);
  EXPECT_EQ(c.dem.pairs.entries().size(), d.dem.pairs.entries().size());
  EXPECT_EQ(c.threads, 0) << "0 = the worker's cores, decided by the job";
  EXPECT_EQ(c.geometry.belt_material, "CB");
  EXPECT_EQ(c.geometry.wall_material, "SW");
  // Default feed: every material, equal shares, library and pair code by name.
  ASSERT_EQ(c.materials.size(), 2u);
  EXPECT_EQ(c.materials[0].name, "brick");
  EXPECT_EQ(c.materials[0].pair_code, "B");
  EXPECT_EQ(c.materials[0].mass_fraction, 0.5);
  EXPECT_FALSE(c.materials[0].library.templates.empty());
  EXPECT_EQ(c.materials[0].library.density, 2541);  // the library's, no density given
  EXPECT_EQ(c.materials[1].pair_code, "SB");
}

TEST(TransportConvert, GivenFieldsAreMapped) {
  const v1::Scenario s = LoadScenario("small_transport.json");
  engine::dem::TransportStudyConfig c;
  std::string error;
  ASSERT_TRUE(ToTransportStudyConfig(s, &c, &error)) << error;
  EXPECT_EQ(c.seed, 7u);
  EXPECT_EQ(c.belt_velocities, std::vector<double>{1.5});
  EXPECT_EQ(c.mass_flows, std::vector<double>{0.05});
  EXPECT_EQ(c.duration, 0.6);
  EXPECT_EQ(c.warmup, 0.3);
  EXPECT_EQ(c.dem.time_step, 2.5e-5);
  EXPECT_EQ(c.geometry.chute_lower_edge_x, -0.15);
  EXPECT_EQ(c.feed_box.min, Eigen::Vector3d(-0.26, 0.04, 0.14));
  EXPECT_EQ(c.histogram_bins, 15);
  EXPECT_EQ(c.materials[1].library.density, 2565);
}

TEST(TransportConvert, ExplicitDensityAndLibraryAndCode) {
  v1::Scenario s = Minimal();
  v1::Material* granite = s.add_materials();
  granite->set_name("granite");
  granite->set_density(2700);
  v1::TransportFeed* f = s.mutable_transport()->add_feed();
  f->set_material("granite");
  f->set_mass_fraction(1);
  f->set_clump_library("sand_lime_brick");
  engine::dem::TransportStudyConfig c;
  std::string error;
  ASSERT_TRUE(ToTransportStudyConfig(s, &c, &error)) << error;
  ASSERT_EQ(c.materials.size(), 1u);
  EXPECT_EQ(c.materials[0].pair_code, "SB") << "the code follows the library";
  EXPECT_EQ(c.materials[0].library.density, 2700);
  const v1::Scenario e = FromTransportStudyConfig(c, s);
  EXPECT_EQ(e.transport().feed(0).clump_library(), "sand_lime_brick");
  EXPECT_EQ(e.transport().feed(0).pair_code(), "SB");
  EXPECT_EQ(e.materials(2).density(), 2700);
}

TEST(TransportConvert, UnknownLibraryAndWrongKindAreRefused) {
  v1::Scenario s = Minimal();
  s.mutable_materials(0)->set_name("granite");
  engine::dem::TransportStudyConfig c;
  std::string error;
  EXPECT_FALSE(ToTransportStudyConfig(s, &c, &error));
  EXPECT_NE(error.find("transport.feed[0].clump_library: unknown clump library 'granite'"), std::string::npos)
      << error;
  v1::Scenario adjustment = Minimal();
  adjustment.mutable_adjustment();
  EXPECT_FALSE(ToTransportStudyConfig(adjustment, &c, &error));
}

TEST(TransportConvert, EffectiveScenarioSpellsEverythingOut) {
  engine::dem::TransportStudyConfig c;
  std::string error;
  ASSERT_TRUE(ToTransportStudyConfig(Minimal(), &c, &error)) << error;
  c.threads = 2;  // what the job ran with
  const v1::Scenario e = FromTransportStudyConfig(c, Minimal());
  const v1::TransportRun& t = e.transport();
  EXPECT_EQ(e.threads(), 2u);
  EXPECT_TRUE(e.has_seed() && e.has_gravity());
  EXPECT_TRUE(e.sorter().belt().has_side_wall_height());
  EXPECT_TRUE(e.sorter().chute().has_angle_deg());
  EXPECT_EQ(t.belt_velocities_size(), 11);
  EXPECT_EQ(t.feed_size(), 2);
  EXPECT_EQ(t.feed(1).clump_library(), "sand_lime_brick");
  EXPECT_EQ(t.dem().pairs_size(), 7) << "the whole seed Tab. 1";
  for (bool has : {t.has_duration(), t.has_warmup(), t.has_feed_box(), t.has_histogram_bins(),
                   t.has_histogram_max_velocity(), t.has_occupancy_window_length(), t.has_occupancy_cell(),
                   t.has_sample_interval(), t.has_snapshot_interval(), t.dem().has_time_step()}) {
    EXPECT_TRUE(has);
  }
  EXPECT_EQ(e.materials(0).density(), 2541);
}

TEST(TransportResultConvert, RowsFieldForField) {
  engine::dem::TransportStudyResult r;
  engine::dem::TransportEdgeStats e;
  e.belt_velocity = 1.5;
  e.mass_flow = 0.05;
  e.material = "brick";
  e.count = 42;
  e.mean_velocity = 1.3;
  e.velocity_p05 = 1.1;
  e.velocity_p95 = 1.45;
  e.slip = 1 - 1.3 / 1.5;
  r.edge.push_back(e);
  engine::dem::TransportPointSummary p;
  p.belt_velocity = 1.5;
  p.sphere_steps = 1LL << 40;
  p.inlet_deferred = 3;
  r.points.push_back(p);
  engine::dem::TransportHistogramBin h;
  h.velocity_lo = 0.15;
  h.velocity_hi = 0.3;
  h.count = 5;
  r.histogram.push_back(h);
  engine::dem::TransportTimeSample t;
  t.time = 0.01;
  t.clumps_in_scene = 9;
  r.time_series.push_back(t);
  const v1::TransportResult out = ToTransportResult(r);
  ASSERT_EQ(out.edge_size(), 1);
  EXPECT_EQ(out.edge(0).material(), "brick");
  EXPECT_EQ(out.edge(0).count(), 42);
  EXPECT_EQ(out.edge(0).velocity_p95(), 1.45);
  EXPECT_EQ(out.edge(0).slip(), e.slip);
  EXPECT_EQ(out.points(0).sphere_steps(), 1LL << 40);
  EXPECT_EQ(out.points(0).inlet_deferred(), 3);
  EXPECT_EQ(out.histogram(0).velocity_hi(), 0.3);
  EXPECT_EQ(out.histogram(0).count(), 5);
  EXPECT_EQ(out.time_series(0).clumps_in_scene(), 9);
}

}  // namespace
}  // namespace sorter::worker

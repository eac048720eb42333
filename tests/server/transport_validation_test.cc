// Validation of the transport run kind: each bad field gives a message naming its path
// and the allowed range; the example scenarios and their effective forms (every default
// spelled out by the worker) pass.
#include "scenario/run_kinds.h"
#include "scenario/transport_validation.h"

#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

#include "engine/dem/transport/builtin_clump_libraries.h"
#include "scenario/scenario_validation.h"
#include "scenario/transport_convert.h"

namespace sorter::server {
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)
namespace {

v1::Material* AddMaterial(v1::Scenario* sc, const std::string& name) {
  v1::Material* m = sc->add_materials();
  m->set_name(name);
  m->set_particle_class(v1::PARTICLE_CLASS_ACCEPT);
  m->set_mass_min(1.2e-5);
  m->set_mass_max(8e-4);
  m->set_projection_area_min(1.45e-5);
  m->set_projection_area_max(8.6e-5);
  return m;
}

// Brick and sand-lime brick, transport with every field absent.
v1::JobSpec TransportSpec() {
  v1::JobSpec spec;
  v1::Scenario* sc = spec.mutable_scenario();
  sc->set_name("transport");
  AddMaterial(sc, "brick");
  AddMaterial(sc, "sand_lime_brick");
  sc->mutable_transport();
  return spec;
}

v1::TransportRun* Tr(v1::JobSpec& spec) { return spec.mutable_scenario()->mutable_transport(); }

void ExpectInvalid(const v1::JobSpec& spec, std::initializer_list<std::string> parts) {
  const Status s = ValidateJobSpec(spec);
  ASSERT_EQ(s.code(), Status::Code::kInvalidArgument) << s.ToString();
  for (const std::string& part : parts) EXPECT_NE(s.message().find(part), std::string::npos) << s.message();
}

void ExpectOk(const v1::JobSpec& spec) {
  const Status s = ValidateJobSpec(spec);
  EXPECT_TRUE(s.ok()) << s.ToString();
}

v1::Scenario LoadScenario(const std::string& name) {
  std::ifstream in(std::string(SORTER_SOURCE_DIR) + "/scenarios/" + name);
  const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  v1::Scenario s;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &s).ok()) << name;
  return s;
}

TEST(TransportValidation, DefaultsPass) {
  ExpectOk(TransportSpec());
  EXPECT_EQ(RunKindOf(TransportSpec().scenario()), "transport");
}

TEST(TransportValidation, BuiltinLibraryNamesMatchTheEngine) {
  EXPECT_EQ(BuiltinClumpLibraryNamesForValidation(), engine::dem::BuiltinClumpLibraryNames());
}

TEST(TransportValidation, VelocitiesAndFlows) {
  v1::JobSpec spec = TransportSpec();
  Tr(spec)->add_belt_velocities(-1);
  Tr(spec)->add_mass_flows(6);
  ExpectInvalid(spec, {"spec.scenario.transport.belt_velocities[0]: must be in (0, 10] m/s, got -1",
                       "spec.scenario.transport.mass_flows[0]: must be in (0, 5] kg/s, got 6"});
  v1::JobSpec many = TransportSpec();
  for (int i = 0; i < 51; ++i) Tr(many)->add_belt_velocities(1);
  for (int i = 0; i < 21; ++i) Tr(many)->add_mass_flows(0.1);
  ExpectInvalid(many, {"belt_velocities: at most 50 values, got 51", "mass_flows: at most 20 values, got 21"});
}

TEST(TransportValidation, FeedMaterialsFractionsAndLibraries) {
  v1::JobSpec spec = TransportSpec();
  v1::TransportFeed* f = Tr(spec)->add_feed();
  f->set_material("granite");
  f->set_mass_fraction(0.5);
  v1::TransportFeed* g = Tr(spec)->add_feed();
  g->set_material("brick");
  g->set_mass_fraction(0.4);
  g->set_clump_library("marble");
  ExpectInvalid(spec, {"transport.feed[0].material: must name a material of the scenario (brick, sand_lime_brick), "
                       "got \"granite\"",
                       "transport.feed[1].clump_library: unknown library \"marble\"; built-in: brick, sand_lime_brick",
                       "transport.feed: mass_fraction values must sum to 1 (within 1e-6), got 0.9"});

  v1::JobSpec zero = TransportSpec();
  Tr(zero)->add_feed()->set_material("brick");
  ExpectInvalid(zero, {"transport.feed[0].mass_fraction: must be in (0, 1], got 0"});

  v1::JobSpec twice = TransportSpec();
  for (int i = 0; i < 2; ++i) {
    Tr(twice)->add_feed()->set_material("brick");
    Tr(twice)->mutable_feed(i)->set_mass_fraction(0.5);
  }
  ExpectInvalid(twice, {"transport.feed[1].material: \"brick\" is fed more than once"});

  v1::JobSpec empty = TransportSpec();
  Tr(empty)->add_feed()->set_mass_fraction(1);
  ExpectInvalid(empty, {"transport.feed[0].material: required"});

  v1::JobSpec too_many = TransportSpec();
  for (int i = 0; i < 17; ++i) Tr(too_many)->add_feed();
  ExpectInvalid(too_many, {"transport.feed: at most 16 feeds, got 17"});

  // Within 1e-6 passes: thirds do not add up to 1 exactly.
  v1::JobSpec thirds = TransportSpec();
  AddMaterial(thirds.mutable_scenario(), "red_brick");
  for (const char* m : {"brick", "sand_lime_brick", "red_brick"}) {
    v1::TransportFeed* t = Tr(thirds)->add_feed();
    t->set_material(m);
    t->set_mass_fraction(0.333333333);
    t->set_clump_library("brick");
  }
  ExpectOk(thirds);
}

TEST(TransportValidation, MaterialWithoutABuiltinLibrary) {
  v1::JobSpec spec = TransportSpec();
  AddMaterial(spec.mutable_scenario(), "granite");
  ExpectInvalid(spec, {"transport.feed: without feed entries every material is fed from the built-in clump library",
                       "material \"granite\" has none"});
  v1::JobSpec named = TransportSpec();
  AddMaterial(named.mutable_scenario(), "granite");
  v1::TransportFeed* f = Tr(named)->add_feed();
  f->set_material("granite");
  f->set_mass_fraction(1);
  ExpectInvalid(named, {"transport.feed[0].clump_library: required: material \"granite\" is not a built-in clump "
                        "library name (brick, sand_lime_brick)"});
  f->set_clump_library("brick");
  ExpectOk(named);  // default pair code from the library: B
}

TEST(TransportValidation, MissingMaterialPairsAreNamed) {
  v1::JobSpec spec = TransportSpec();
  AddMaterial(spec.mutable_scenario(), "granite");
  for (const char* m : {"brick", "granite"}) {
    v1::TransportFeed* f = Tr(spec)->add_feed();
    f->set_material(m);
    f->set_mass_fraction(0.5);
    f->set_clump_library("brick");
  }
  Tr(spec)->mutable_feed(1)->set_pair_code("GR");
  ExpectInvalid(spec, {"spec.scenario.transport.dem.pairs: a material pair is missing from the table: (B, GR) for brick against granite",
                       "(GR, GR) for granite against granite", "(GR, CB) for granite against the conveyor belt",
                       "(GR, SW) for granite against the sorter walls"});
  for (const char* other : {"B", "GR", "CB", "SW"}) {
    v1::MaterialPair* p = Tr(spec)->mutable_dem()->add_pairs();
    p->set_a("GR");
    p->set_b(other);
    p->set_restitution(0.3);
    p->set_sliding_friction(0.5);
    p->set_rolling_friction(0.01);
  }
  ExpectOk(spec);

  v1::JobSpec bad = TransportSpec();
  v1::TransportFeed* f = Tr(bad)->add_feed();
  f->set_material("brick");
  f->set_mass_fraction(1);
  f->set_pair_code("no spaces");
  ExpectInvalid(bad, {"transport.feed[0].pair_code: must match [A-Za-z0-9_-]{1,64}"});
}

TEST(TransportValidation, DurationWarmupAndIntervals) {
  v1::JobSpec spec = TransportSpec();
  Tr(spec)->set_duration(0.6);
  Tr(spec)->set_warmup(0.6);
  Tr(spec)->set_sample_interval(0.7);
  Tr(spec)->set_snapshot_interval(-1);
  ExpectInvalid(spec, {"transport.warmup: must be in [0, 0.6) s, got 0.6",
                       "transport.sample_interval: must be in [0.0001, 0.6] s (up to duration), got 0.7",
                       "transport.snapshot_interval: must be in [0, 0.6] s (up to duration), got -1"});
  v1::JobSpec short_run = TransportSpec();
  Tr(short_run)->set_duration(1.0);
  ExpectInvalid(short_run, {"transport.warmup: must be in [0, 1) s (the default warmup 1.5 s needs a longer duration)"});
  v1::JobSpec long_run = TransportSpec();
  Tr(long_run)->set_duration(601);
  ExpectInvalid(long_run, {"transport.duration: must be in (0, 600] s, got 601"});
  v1::JobSpec snapshots = TransportSpec();
  Tr(snapshots)->set_snapshot_interval(0.1);
  ExpectOk(snapshots);
  v1::JobSpec zero_snapshots = TransportSpec();
  Tr(zero_snapshots)->set_snapshot_interval(0);
  ExpectOk(zero_snapshots);
}

TEST(TransportValidation, HistogramAndOccupancy) {
  v1::JobSpec spec = TransportSpec();
  Tr(spec)->set_histogram_bins(0);
  Tr(spec)->set_histogram_max_velocity(0);
  Tr(spec)->set_occupancy_window_length(0.6);
  Tr(spec)->set_occupancy_cell(1e-6);
  ExpectInvalid(spec, {"transport.histogram_bins: must be in [1, 1000], got 0",
                       "transport.histogram_max_velocity: must be in (0, 100] m/s, got 0",
                       "transport.occupancy_window_length: must be in (0, 0.554] m (up to sorter.belt.length), got 0.6",
                       "transport.occupancy_cell: must be in [0.00001, 0.01] m, got 1e-06"});
  v1::JobSpec cells = TransportSpec();
  cells.mutable_scenario()->mutable_sorter()->mutable_belt()->set_width(5);
  cells.mutable_scenario()->mutable_sorter()->mutable_belt()->set_length(10);
  Tr(cells)->set_occupancy_window_length(10);
  Tr(cells)->set_occupancy_cell(1e-4);
  ExpectInvalid(cells, {"transport.occupancy_cell: the occupancy raster would have"});
}

TEST(TransportValidation, OutputSizesAreBounded) {
  v1::JobSpec spec = TransportSpec();
  Tr(spec)->set_duration(600);
  Tr(spec)->set_sample_interval(1e-4);
  ExpectInvalid(spec, {"transport.sample_interval: the time series would have", "rows, at most 2000000"});
}

TEST(TransportValidation, DemSettings) {
  v1::JobSpec spec = TransportSpec();
  Tr(spec)->mutable_dem()->set_time_step(1e-4);
  ExpectInvalid(spec, {"transport.dem.time_step: too large for the contact time"});
}

TEST(TransportValidation, HertzMindlinFields) {
  v1::JobSpec spec = TransportSpec();
  v1::DemSettings* d = Tr(spec)->mutable_dem();
  d->mutable_contact_models()->set_normal("hertz_mindlin");
  // The linear law's step check does not apply to Hertz (the engine checks the shortest
  // Hertz contact when it builds the scene).
  d->set_time_step(1e-4);
  ExpectOk(spec);
  d->set_young_modulus(1e3);
  d->set_hertz_check_speed(0);
  v1::MaterialElasticity* e = d->add_elasticity();
  e->set_material("B");
  e->set_young_modulus(2e13);
  e->set_poisson_ratio(0.5);
  d->add_elasticity()->set_material("B");
  d->mutable_elasticity(1)->set_young_modulus(1e8);
  d->add_elasticity()->set_material("granite");
  d->mutable_elasticity(2)->set_young_modulus(1e8);
  d->mutable_contact_models()->set_normal_variant("tsuji");
  ExpectInvalid(spec, {"transport.dem.young_modulus: must be in [100000, 1e+12] Pa, got 1000",
                       "transport.dem.hertz_check_speed: must be in [0.01, 100] m/s, got 0",
                       "transport.dem.elasticity[0].young_modulus: must be in [100000, 1e+12] Pa, got 2e+13",
                       "transport.dem.elasticity[0].poisson_ratio: must be in [0, 0.5), got 0.5",
                       "transport.dem.elasticity[1].material: \"B\" appears more than once",
                       "transport.dem.elasticity[2].material: \"granite\" is in no material pair; known: B, CB, SB, SW",
                       "transport.dem.contact_models.normal_variant: unknown model \"tsuji\"; allowed: corrected, edem"});
  v1::JobSpec mindlin = TransportSpec();
  Tr(mindlin)->mutable_dem()->mutable_contact_models()->set_tangential("mindlin_no_slip");
  ExpectInvalid(mindlin, {"transport.dem.contact_models.tangential: \"mindlin_no_slip\" needs normal \"hertz_mindlin\", "
                          "got \"linear_spring_dashpot\""});
}

TEST(TransportValidation, FeedBoxMustLieAboveTheChute) {
  auto with_box = [](double x0, double y0, double z0, double x1, double y1, double z1) {
    v1::JobSpec spec = TransportSpec();
    v1::Box* b = Tr(spec)->mutable_feed_box();
    b->mutable_min()->set_x(x0);
    b->mutable_min()->set_y(y0);
    b->mutable_min()->set_z(z0);
    b->mutable_max()->set_x(x1);
    b->mutable_max()->set_y(y1);
    b->mutable_max()->set_z(z1);
    return spec;
  };
  ExpectOk(with_box(-0.64, 0.04, 0.17, -0.54, 0.10, 0.40));  // the documented default
  ExpectInvalid(with_box(-0.5, 0, 0, -0.6, 0.1, 0.1), {"transport.feed_box.max.x: must be greater than min.x"});
  ExpectInvalid(with_box(-0.60, 0.04, 0.3, -0.45, 0.10, 0.40),
                {"transport.feed_box.min.x: box x range [-0.6, -0.45] m must lie over the chute",
                 "x in [-0.6414214, -0.5] m, y in [0, 0.14] m)"});
  ExpectInvalid(with_box(-0.60, -0.01, 0.3, -0.55, 0.10, 0.40), {"transport.feed_box.min.y: box y range"});
  ExpectInvalid(with_box(-0.60, 0.04, 0.1, -0.55, 0.10, 0.40),
                {"transport.feed_box.min.z: must be above the chute surface under the box (z = 0.12 m at x = -0.6), got 0.1"});
  // The chute moves the allowed region along.
  v1::JobSpec moved = with_box(-0.26, 0.04, 0.14, -0.19, 0.10, 0.22);
  ExpectInvalid(moved, {"must lie over the chute"});
  moved.mutable_scenario()->mutable_sorter()->mutable_chute()->set_lower_edge_x(-0.15);
  ExpectOk(moved);
}

TEST(TransportValidation, ChuteAndSideWalls) {
  v1::JobSpec spec = TransportSpec();
  v1::Sorter* s = spec.mutable_scenario()->mutable_sorter();
  s->mutable_belt()->set_side_wall_height(0);
  s->mutable_chute()->set_length(3);
  s->mutable_chute()->set_angle_deg(90);
  s->mutable_chute()->set_lower_edge_x(-0.6);
  s->mutable_chute()->set_lower_edge_z(-0.01);
  ExpectInvalid(spec, {"spec.scenario.sorter.belt.side_wall_height: must be in (0, 1] m, got 0",
                       "spec.scenario.sorter.chute.length: must be in (0, 2] m, got 3",
                       "spec.scenario.sorter.chute.angle_deg: must be in (0, 90) deg, got 90",
                       "spec.scenario.sorter.chute.lower_edge_x: must be in [-0.554, 0] m",
                       "spec.scenario.sorter.chute.lower_edge_z: must be in [0, 1] m, got -0.01"});
}

// The worker's effective scenario (every default spelled out) is itself valid, and mapping
// it again changes nothing.
TEST(TransportValidation, EffectiveScenariosRevalidateAndAreFixedPoints) {
  for (const char* name : {"small_transport.json", "seed_transport.json"}) {
    v1::JobSpec spec;
    *spec.mutable_scenario() = LoadScenario(name);
    ExpectOk(spec);
    engine::dem::TransportStudyConfig config;
    std::string error;
    ASSERT_TRUE(scenario::ToTransportStudyConfig(spec.scenario(), &config, &error)) << name << ": " << error;
    v1::JobSpec effective;
    *effective.mutable_scenario() = scenario::FromTransportStudyConfig(config, spec.scenario());
    ExpectOk(effective);
    engine::dem::TransportStudyConfig again;
    ASSERT_TRUE(scenario::ToTransportStudyConfig(effective.scenario(), &again, &error)) << error;
    const v1::Scenario twice = scenario::FromTransportStudyConfig(again, effective.scenario());
    std::string report;
    google::protobuf::util::MessageDifferencer diff;
    diff.ReportDifferencesToString(&report);
    EXPECT_TRUE(diff.Compare(effective.scenario(), twice)) << name << ": " << report;
  }
  v1::JobSpec defaults = TransportSpec();
  engine::dem::TransportStudyConfig config;
  std::string error;
  ASSERT_TRUE(scenario::ToTransportStudyConfig(defaults.scenario(), &config, &error)) << error;
  v1::JobSpec effective;
  *effective.mutable_scenario() = scenario::FromTransportStudyConfig(config, defaults.scenario());
  ExpectOk(effective);
}

}  // namespace
}  // namespace sorter::server

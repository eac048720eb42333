// Validation of the sorting run kind (server/sorting_validation.h): each rule gives a
// message naming its field path and what is allowed, with the exact text pieces a user
// reads; the example scenarios and the worker's effective scenarios (every default
// spelled out) pass.
#include "scenario/run_kinds.h"
#include "scenario/sorting_validation.h"

#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

#include "engine/dem/transport/builtin_clump_libraries.h"
#include "scenario/scenario_validation.h"
#include "scenario/sorting_convert.h"

namespace sorter::server {
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)
namespace {

v1::Material* AddMaterial(v1::Scenario* sc, const std::string& name, v1::ParticleClass cls) {
  v1::Material* m = sc->add_materials();
  m->set_name(name);
  m->set_particle_class(cls);
  m->set_mass_min(1.2e-5);
  m->set_mass_max(8e-4);
  m->set_projection_area_min(1.45e-5);
  m->set_projection_area_max(8.6e-5);
  return m;
}

// Brick (accept) and sand-lime brick (reject), tracking with instantaneous valves, every
// sorting_run field absent.
v1::JobSpec SortingSpec() {
  v1::JobSpec spec;
  v1::Scenario* sc = spec.mutable_scenario();
  sc->set_name("sorting");
  AddMaterial(sc, "brick", v1::PARTICLE_CLASS_ACCEPT);
  AddMaterial(sc, "sand_lime_brick", v1::PARTICLE_CLASS_REJECT);
  sc->mutable_sorting()->set_model(v1::SORTING_MODEL_TRACKING);
  sc->mutable_sorting()->set_valve_mode(v1::VALVE_MODE_INSTANTANEOUS);
  sc->mutable_sorting_run();
  return spec;
}

v1::SortingRun* SortingRunOf(v1::JobSpec& spec) { return spec.mutable_scenario()->mutable_sorting_run(); }
v1::Sorter* Sorter(v1::JobSpec& spec) { return spec.mutable_scenario()->mutable_sorter(); }

// The seed's initial arrangement, explicit: valid as it stands.
v1::SortingArrangement* Explicit(v1::JobSpec& spec) {
  SortingRunOf(spec)->set_arrangement(v1::ARRANGEMENT_MODE_EXPLICIT);
  v1::SortingArrangement* a = SortingRunOf(spec)->mutable_explicit_arrangement();
  a->set_nozzle_x(0.004);
  a->set_jet_angle_deg(29.6);
  a->set_reject_x(0.12);
  a->set_opening_angle_deg(60.4);
  a->set_accept_x(0.19);
  a->set_activation_x(0.03);
  a->set_activation_duration(4.4e-3);
  return a;
}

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

TEST(SortingValidation, DefaultsPassAndTheKindIsSorting) {
  ExpectOk(SortingSpec());
  EXPECT_EQ(RunKindOf(SortingSpec().scenario()), "sorting");
  EXPECT_NE(scenario::FindRunKindByName("sorting"), nullptr);
  v1::JobSpec spec = SortingSpec();
  Explicit(spec);
  ExpectOk(spec);
}

TEST(SortingValidation, ModelAndValveModeAreRequired) {
  v1::JobSpec spec = SortingSpec();
  spec.mutable_scenario()->clear_sorting();
  ExpectInvalid(spec, {"spec.scenario.sorting.model: required for a sorting run; allowed: SORTING_MODEL_LINE_SCAN, "
                       "SORTING_MODEL_TRACKING, SORTING_MODEL_IDEAL_CONSTANT_VELOCITY",
                       "spec.scenario.sorting.valve_mode: required for a sorting run; allowed: "
                       "VALVE_MODE_INSTANTANEOUS, VALVE_MODE_LAGGED"});
}

TEST(SortingValidation, LaggedOverlapMustBeAKnownValue) {
  v1::JobSpec spec = SortingSpec();
  spec.mutable_scenario()->mutable_sorting()->set_valve_mode(v1::VALVE_MODE_LAGGED);
  spec.mutable_scenario()->mutable_sorting()->set_lagged_overlap(static_cast<v1::LaggedOverlap>(7));
  ExpectInvalid(spec, {"spec.scenario.sorting.lagged_overlap: unknown value 7; allowed: LAGGED_OVERLAP_NARROW, "
                       "LAGGED_OVERLAP_MERGE (or unset for the default)"});
  spec.mutable_scenario()->mutable_sorting()->set_lagged_overlap(v1::LAGGED_OVERLAP_MERGE);
  ExpectOk(spec);
  spec.mutable_scenario()->mutable_sorting()->clear_lagged_overlap();  // default narrow
  ExpectOk(spec);
}

TEST(SortingValidation, WalledContainersNeedAKnownValueAndAnExplicitArrangement) {
  v1::JobSpec spec = SortingSpec();
  SortingRunOf(spec)->set_containers(static_cast<v1::ContainerModel>(9));
  ExpectInvalid(spec, {"spec.scenario.sorting_run.containers: unknown value 9; allowed: CONTAINER_MODEL_CAPTURE_PLANES, "
                       "CONTAINER_MODEL_WALLED (or unset for the default)"});
  SortingRunOf(spec)->set_containers(v1::CONTAINER_MODEL_WALLED);  // with the default (optimised) arrangement
  ExpectInvalid(spec, {"spec.scenario.sorting_run.containers: CONTAINER_MODEL_WALLED needs arrangement "
                       "ARRANGEMENT_MODE_EXPLICIT"});
  Explicit(spec);
  ExpectOk(spec);
}

TEST(SortingValidation, SnapshotIntervalIsBoundedByTheDurationAndTheFrameCount) {
  v1::JobSpec spec = SortingSpec();
  SortingRunOf(spec)->set_duration(2.0);
  SortingRunOf(spec)->set_snapshot_interval(0.05);
  ExpectOk(spec);
  SortingRunOf(spec)->set_snapshot_interval(3.0);
  ExpectInvalid(spec, {"spec.scenario.sorting_run.snapshot_interval: must be in (0, 2] s (up to duration), got 3"});
  SortingRunOf(spec)->set_snapshot_interval(-1.0);
  ExpectInvalid(spec, {"spec.scenario.sorting_run.snapshot_interval: must be in (0, 2] s (up to duration), got -1"});
  SortingRunOf(spec)->set_snapshot_interval(1e-4);
  ExpectInvalid(spec, {"spec.scenario.sorting_run.snapshot_interval: at most 10000 frames, got 20000"});
}

TEST(SortingValidation, TrackingFrameRateMustSeeAParticleTwice) {
  // v_max = 1.5 * 1.1 + 0.5 = 2.15 m/s over 0.1 m: 43 Hz.
  EXPECT_DOUBLE_EQ(TrackingMaxParticleVelocity(1.1), 2.15);
  EXPECT_NEAR(TrackingMinimumFrameRate(1.1, 0.1), 43.0, 1e-12);
  v1::JobSpec spec = SortingSpec();
  SortingRunOf(spec)->mutable_detection()->set_frame_rate(10);
  ExpectInvalid(spec, {"spec.scenario.sorting_run.detection.frame_rate: 10 Hz is too low to see a particle twice in "
                       "the 0.1 m camera area at up to 2.15 m/s; at least 43 Hz"});
  SortingRunOf(spec)->mutable_detection()->set_frame_rate(43);  // the minimum the message names passes
  ExpectOk(spec);
  SortingRunOf(spec)->mutable_detection()->set_frame_rate(42.9);
  ExpectInvalid(spec, {"detection.frame_rate: 42.9 Hz is too low"});
  // The other models have no frames.
  spec.mutable_scenario()->mutable_sorting()->set_model(v1::SORTING_MODEL_LINE_SCAN);
  ExpectOk(spec);

  // The default rate is checked too: 200 Hz at 10 m/s (v_max 15.5 m/s) needs 310 Hz.
  v1::JobSpec fast = SortingSpec();
  SortingRunOf(fast)->set_belt_velocity(10);
  ExpectInvalid(fast, {"detection.frame_rate: the default 200 Hz is too low to see a particle twice in the 0.1 m "
                       "camera area at up to 15.5 m/s; at least 310 Hz"});
  // A shorter camera area needs a faster camera.
  v1::JobSpec short_area = SortingSpec();
  SortingRunOf(short_area)->mutable_detection()->set_camera_length(0.01);
  ExpectInvalid(short_area, {"at up to 2.15 m/s; at least 430 Hz"});
}

TEST(SortingValidation, NozzleBarOutsideTheDomain) {
  v1::JobSpec upstream = SortingSpec();
  Explicit(upstream)->set_nozzle_x(-0.01);
  ExpectInvalid(upstream, {"spec.scenario.sorting_run.explicit_arrangement.nozzle_x: -0.01 m puts the nozzle bar "
                           "outside the domain: the outlet must lie downstream of the belt edge, x in (0, 1] m"});
  // Under OPTIMISE the initial x of scenario.sorter is named.
  v1::JobSpec initial = SortingSpec();
  Sorter(initial)->mutable_nozzle_bar()->set_x(0);
  ExpectInvalid(initial, {"spec.scenario.sorter.nozzle_bar.x: 0 m puts the nozzle bar outside the domain"});

  v1::JobSpec above = SortingSpec();
  Sorter(above)->mutable_nozzle_bar()->set_z(0.01);
  ExpectInvalid(above, {"spec.scenario.sorter.nozzle_bar.z: 0.01 m puts the nozzle bar outside the domain: the outlet "
                        "must lie below the belt surface and above the accept opening, z in (-0.15, 0) m"});
  v1::JobSpec low = SortingSpec();
  Sorter(low)->mutable_nozzle_bar()->set_z(-0.2);
  ExpectInvalid(low, {"spec.scenario.sorter.nozzle_bar.z: -0.2 m puts the nozzle bar outside the domain"});

  v1::JobSpec narrow = SortingSpec();
  Sorter(narrow)->mutable_nozzle_bar()->set_nozzle_count(20);
  ExpectInvalid(narrow, {"spec.scenario.sorter.nozzle_bar.nozzle_count: 20 nozzles x 0.005 m pitch = 0.1 m do not "
                         "cover the 0.14 m belt width; at least 28 nozzles at this pitch"});
  Sorter(narrow)->mutable_nozzle_bar()->set_nozzle_count(28);  // 0.14 m exactly
  ExpectOk(narrow);

  // The outlet inside the reject container: pivot (0.05, -0.05), opening up to (0.021,
  // 0.001), the container behind it to the right; the outlet (0.04, -0.0185) is 7 mm
  // behind the opening, 32 mm along it.
  v1::JobSpec inside = SortingSpec();
  Explicit(inside)->set_nozzle_x(0.04);
  SortingRunOf(inside)->mutable_explicit_arrangement()->set_reject_x(0.05);
  Sorter(inside)->mutable_reject_container()->set_z(-0.05);
  ExpectInvalid(inside, {"explicit_arrangement.nozzle_x: the nozzle outlet (x 0.04, z -0.0185) m lies inside the "
                         "reject container"});
  Explicit(inside)->set_nozzle_x(0.03);  // 2 mm in front of the opening
  ExpectOk(inside);
}

TEST(SortingValidation, ContainersMustNotIntersectTheBelt) {
  v1::JobSpec reject = SortingSpec();
  Explicit(reject)->set_reject_x(-0.05);
  ExpectInvalid(reject, {"spec.scenario.sorting_run.explicit_arrangement.reject_x: the reject container (pivot x "
                         "-0.05, z -0.02 m, opening 60.4 deg) intersects the belt (the belt slab x in [-0.554, 0] m, "
                         "z in [-0.01, 0] m)"});
  v1::JobSpec initial = SortingSpec();
  Sorter(initial)->mutable_reject_container()->set_x(-0.05);
  ExpectInvalid(initial, {"spec.scenario.sorter.reject_container.x: the reject container (pivot x -0.05"});

  // The accept box right under the edge, its opening in the belt slab.
  v1::JobSpec accept = SortingSpec();
  Explicit(accept)->set_accept_x(0.0);
  Sorter(accept)->mutable_accept_container()->set_z(-0.005);
  Sorter(accept)->mutable_nozzle_bar()->set_z(-0.002);
  ExpectInvalid(accept, {"spec.scenario.sorting_run.explicit_arrangement.accept_x: the accept container (x in [-0.03, "
                         "0.03] m, z in [-0.105, -0.005] m) intersects the belt"});
  // Under OPTIMISE the accept x is not known: its opening must be below the slab.
  v1::JobSpec optimised = SortingSpec();
  Sorter(optimised)->mutable_accept_container()->set_z(-0.005);
  Sorter(optimised)->mutable_nozzle_bar()->set_z(-0.002);
  ExpectInvalid(optimised, {"spec.scenario.sorter.accept_container.z: with an optimised arrangement the accept "
                            "opening must lie below the belt slab (z < -0.01 m)"});

  // Accept box over the reject pivot (0.12, -0.02).
  v1::JobSpec overlap = SortingSpec();
  Explicit(overlap)->set_accept_x(0.15);
  Sorter(overlap)->mutable_accept_container()->set_z(-0.015);
  Sorter(overlap)->mutable_nozzle_bar()->set_z(-0.012);
  ExpectInvalid(overlap, {"explicit_arrangement.accept_x: the accept container intersects the reject container"});
}

TEST(SortingValidation, EveryFeedMaterialNeedsItsClass) {
  v1::JobSpec spec = SortingSpec();
  spec.mutable_scenario()->mutable_materials(0)->set_particle_class(v1::PARTICLE_CLASS_UNSPECIFIED);
  ExpectInvalid(spec, {"spec.scenario.sorting_run.feed: material \"brick\" has no particle_class: a sorting run "
                       "needs the class of every feed material (PARTICLE_CLASS_ACCEPT or PARTICLE_CLASS_REJECT)"});
  v1::TransportFeed* f = SortingRunOf(spec)->add_feed();
  f->set_material("brick");
  f->set_mass_fraction(1);
  ExpectInvalid(spec, {"spec.scenario.sorting_run.feed[0].material: material \"brick\" has no particle_class"});
}

TEST(SortingValidation, FeedAndDemFollowTheTransportRules) {
  v1::JobSpec spec = SortingSpec();
  v1::TransportFeed* f = SortingRunOf(spec)->add_feed();
  f->set_material("granite");
  f->set_mass_fraction(0.5);
  SortingRunOf(spec)->mutable_dem()->set_time_step(1e-4);
  ExpectInvalid(spec, {"spec.scenario.sorting_run.feed[0].material: must name a material of the scenario (brick, "
                       "sand_lime_brick), got \"granite\"",
                       "spec.scenario.sorting_run.feed: mass_fraction values must sum to 1 (within 1e-6), got 0.5",
                       "spec.scenario.sorting_run.dem.time_step"});
  v1::JobSpec box = SortingSpec();
  v1::Box* b = SortingRunOf(box)->mutable_feed_box();
  b->mutable_min()->set_x(0.1);
  b->mutable_min()->set_y(0.04);
  b->mutable_min()->set_z(0.2);
  b->mutable_max()->set_x(0.2);
  b->mutable_max()->set_y(0.1);
  b->mutable_max()->set_z(0.3);
  ExpectInvalid(box, {"spec.scenario.sorting_run.feed_box.min.x: box x range [0.1, 0.2] m must lie over the chute"});
}

TEST(SortingValidation, ExplicitParticles) {
  v1::JobSpec spec = SortingSpec();
  SortingRunOf(spec)->set_mass_flow(0);
  ExpectInvalid(spec, {"spec.scenario.sorting_run.mass_flow: 0 feeds nothing: give particles, or a mass flow in (0, 5] "
                       "kg/s"});
  v1::SortingParticle* p = SortingRunOf(spec)->add_particles();
  p->set_material("sand_lime_brick");
  p->set_template_index(13);  // the last of its 14 templates
  ExpectOk(spec);
  p->set_template_index(14);
  v1::SortingParticle* q = SortingRunOf(spec)->add_particles();
  q->set_material("granite");
  q->mutable_position()->set_z(std::nan(""));
  v1::SortingParticle* r = SortingRunOf(spec)->add_particles();
  r->set_material("brick");
  r->set_template_index(15);  // brick has 15
  ExpectInvalid(spec, {"spec.scenario.sorting_run.particles[0].template_index: must be in [0, 13], got 14",
                       "spec.scenario.sorting_run.particles[1].material: must be a feed material (brick, "
                       "sand_lime_brick), got \"granite\"",
                       "spec.scenario.sorting_run.particles[1].position: must be finite",
                       "spec.scenario.sorting_run.particles[2].template_index: must be in [0, 14], got 15"});
  // Only fed materials may be placed.
  v1::JobSpec fed = SortingSpec();
  v1::TransportFeed* f = SortingRunOf(fed)->add_feed();
  f->set_material("brick");
  f->set_mass_fraction(1);
  SortingRunOf(fed)->add_particles()->set_material("sand_lime_brick");
  ExpectInvalid(fed, {"particles[0].material: must be a feed material (brick), got \"sand_lime_brick\""});

  v1::JobSpec many = SortingSpec();
  for (int i = 0; i < kMaxSortingParticles + 1; ++i) SortingRunOf(many)->add_particles()->set_material("brick");
  ExpectInvalid(many, {"sorting_run.particles: at most 10000 particles, got 10001"});
}

TEST(SortingValidation, ExplicitArrangementRangesAndMode) {
  v1::JobSpec spec = SortingSpec();
  v1::SortingArrangement* a = Explicit(spec);
  a->set_activation_duration(0);
  a->set_opening_angle_deg(180);
  a->set_activation_x(1.5);
  a->set_jet_angle_deg(91);
  ExpectInvalid(spec, {"explicit_arrangement.activation_duration: must be in (0, 0.1] s, got 0",
                       "explicit_arrangement.opening_angle_deg: must be in (0, 180) deg, got 180",
                       "explicit_arrangement.activation_x: must be in [0, 1] m, got 1.5",
                       "explicit_arrangement.jet_angle_deg: must be in [-90, 90] deg, got 91"});

  v1::JobSpec missing = SortingSpec();
  SortingRunOf(missing)->set_arrangement(v1::ARRANGEMENT_MODE_EXPLICIT);
  SortingRunOf(missing)->mutable_adjustment()->set_population(40);
  ExpectInvalid(missing, {"sorting_run.explicit_arrangement: required with arrangement = ARRANGEMENT_MODE_EXPLICIT",
                          "sorting_run.adjustment: optimiser settings apply only with arrangement = "
                          "ARRANGEMENT_MODE_OPTIMISE"});

  v1::JobSpec stray = SortingSpec();
  SortingRunOf(stray)->mutable_explicit_arrangement()->set_nozzle_x(0.01);
  ExpectInvalid(stray, {"sorting_run.explicit_arrangement: only with arrangement = ARRANGEMENT_MODE_EXPLICIT"});

  v1::JobSpec ga = SortingSpec();
  SortingRunOf(ga)->mutable_adjustment()->set_population(3);
  SortingRunOf(ga)->mutable_adjustment()->set_max_generations(0);
  ExpectInvalid(ga, {"sorting_run.adjustment.population: must be in [4, 10000], got 3",
                     "sorting_run.adjustment.max_generations: must be in [1, 10000], got 0"});
  v1::JobSpec lift = SortingSpec();
  SortingRunOf(lift)->mutable_adjustment()->set_clearance(0.2);
  SortingRunOf(lift)->mutable_adjustment()->set_opening_margin(0.03);  // l_c / 2 = 0.0293
  SortingRunOf(lift)->mutable_adjustment()->set_representative_pairing(static_cast<v1::RepresentativePairing>(5));
  ExpectInvalid(lift, {"sorting_run.adjustment.clearance: must be in [0, 0.1] m, got 0.2",
                       "sorting_run.adjustment.opening_margin: must be in [0, 0.0293) m (below "
                       "reject_container.opening_length / 2), got 0.03",
                       "sorting_run.adjustment.representative_pairing: unknown value 5"});
  v1::JobSpec unknown = SortingSpec();
  SortingRunOf(unknown)->set_arrangement(static_cast<v1::ArrangementMode>(7));
  SortingRunOf(unknown)->set_drag_area(static_cast<v1::DragArea>(9));
  ExpectInvalid(unknown, {"sorting_run.arrangement: unknown value 7", "sorting_run.drag_area: unknown value 9"});
}

TEST(SortingValidation, RunAndDetectionRanges) {
  v1::JobSpec spec = SortingSpec();
  v1::SortingRun* r = SortingRunOf(spec);
  r->set_belt_velocity(0);
  r->set_mass_flow(6);
  r->set_duration(2);
  r->set_warmup(2);
  r->set_rate_sample_interval(3);
  r->set_target_interval_width(1.5);
  v1::Detection* d = r->mutable_detection();
  d->set_detect_x(0.01);
  d->set_position_noise(0.02);
  d->set_misclassification(0.6);
  d->set_tracking_measurement_sigma(0);
  d->set_max_nozzles(4);
  d->set_mean_particle_velocity(-1);
  ExpectInvalid(spec, {"sorting_run.belt_velocity: must be in (0, 10] m/s, got 0",
                       "sorting_run.mass_flow: must be in [0, 5] kg/s, got 6",
                       "sorting_run.warmup: must be in [0, 2) s, got 2",
                       "sorting_run.rate_sample_interval: must be in [0.001, 2] s (up to duration), got 3",
                       "sorting_run.target_interval_width: must be in [0, 1], got 1.5",
                       "sorting_run.detection.detect_x: must be in [-0.554, 0] m (from -belt.length to the edge), got "
                       "0.01",
                       "sorting_run.detection.position_noise: must be in [0, 0.01] m, got 0.02",
                       "sorting_run.detection.misclassification: must be in [0, 0.5], got 0.6",
                       "sorting_run.detection.tracking_measurement_sigma: must be in [1e-06, 0.01] m, got 0",
                       "sorting_run.detection.max_nozzles: must be in [1, 3], got 4"});
  // The camera area must lie on the belt: [-0.55 - 0.1, -0.55] starts before -0.554.
  v1::JobSpec area = SortingSpec();
  SortingRunOf(area)->mutable_detection()->set_detect_x(-0.55);
  ExpectInvalid(area, {"sorting_run.detection.camera_length: the camera area [-0.65, -0.55] m must lie on the belt "
                       "(x >= -0.554 m)"});
  // The default warm-up (1 s) needs a longer run.
  v1::JobSpec short_run = SortingSpec();
  SortingRunOf(short_run)->set_duration(0.5);
  ExpectInvalid(short_run, {"sorting_run.warmup: must be in [0, 0.5) s (the default warmup 1 s needs a longer "
                            "duration), got 1"});
}

TEST(SortingValidation, TemplateCountsMatchTheEngine) {
  for (const std::string& name : engine::dem::BuiltinClumpLibraryNames()) {
    engine::ClumpLibrary library;
    ASSERT_EQ(engine::dem::LoadBuiltinClumpLibrary(name, &library), "");
    EXPECT_EQ(BuiltinClumpTemplateCountForValidation(name), static_cast<int>(library.templates.size())) << name;
  }
  EXPECT_EQ(BuiltinClumpTemplateCountForValidation("granite"), 0);
}

TEST(SortingValidation, ExampleScenariosAndTheirEffectiveFormsPass) {
  for (const char* name : {"small_sorting.json", "seed_sorting_100gs.json", "seed_sorting_500gs.json"}) {
    SCOPED_TRACE(name);
    v1::JobSpec spec;
    *spec.mutable_scenario() = LoadScenario(name);
    ExpectOk(spec);
    engine::sorting::SortingRunConfig config;
    std::string error;
    ASSERT_TRUE(scenario::ToSortingRunConfig(spec.scenario(), &config, &error)) << error;
    v1::JobSpec effective;
    *effective.mutable_scenario() = scenario::FromSortingRunConfig(config, spec.scenario());
    ExpectOk(effective);
    // Mapping the effective form again changes nothing: it holds every value the run used.
    engine::sorting::SortingRunConfig again;
    ASSERT_TRUE(scenario::ToSortingRunConfig(effective.scenario(), &again, &error)) << error;
    EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(
        scenario::FromSortingRunConfig(again, effective.scenario()), effective.scenario()));
  }
  // The explicit form too.
  v1::JobSpec spec = SortingSpec();
  Explicit(spec);
  engine::sorting::SortingRunConfig config;
  std::string error;
  ASSERT_TRUE(scenario::ToSortingRunConfig(spec.scenario(), &config, &error)) << error;
  v1::JobSpec effective;
  *effective.mutable_scenario() = scenario::FromSortingRunConfig(config, spec.scenario());
  ExpectOk(effective);
}

// A grid field file is for the 3D jets of sorting runs only.
TEST(SortingValidation, GridFileOnlyForSortingRuns) {
  v1::JobSpec spec = SortingSpec();
  spec.mutable_scenario()->mutable_jet()->set_grid_file("/data/fields/nozzle.h5");
  // Without an asset folder a server path is refused (scenario/asset_policy.h); with one,
  // only a relative path to a file inside it passes.
  ExpectInvalid(spec, {"spec.scenario.jet.grid_file: server file paths are not accepted"});
  spec.mutable_scenario()->mutable_jet()->set_grid_file(std::string(5000, 'a'));
  ExpectInvalid(spec, {"spec.scenario.jet.grid_file: at most 4096 characters"});
  spec.mutable_scenario()->mutable_jet()->set_grid_file("/data/fields/nozzle.h5");
  spec.mutable_scenario()->mutable_adjustment();
  ExpectInvalid(spec, {"spec.scenario.jet.grid_file: only sorting runs (and sweeps of them) use a grid field"});
}

}  // namespace
}  // namespace sorter::server

// Scenario -> SortingRunConfig field by field (defaults from the engine, given values
// mapped, the warm-up arrangement of OPTIMISE), refusals naming the field, and engine
// result -> SortingResult and nozzle log blocks.
#include "scenario/run_kinds.h"
#include "scenario/sorting_convert.h"

#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "storage/grid_field_file.h"
#include "worker/sorting_result_convert.h"

namespace sorter::worker {
using namespace ::sorter::scenario;  // NOLINT(google-build-using-namespace)
namespace {

namespace es = engine::sorting;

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
  s.add_materials()->set_name("brick");
  s.mutable_materials(0)->set_particle_class(v1::PARTICLE_CLASS_ACCEPT);
  s.add_materials()->set_name("sand_lime_brick");
  s.mutable_materials(1)->set_particle_class(v1::PARTICLE_CLASS_REJECT);
  s.mutable_sorting()->set_model(v1::SORTING_MODEL_LINE_SCAN);
  s.mutable_sorting()->set_valve_mode(v1::VALVE_MODE_LAGGED);
  s.mutable_sorting_run();
  return s;
}

TEST(SortingConvert, AbsentFieldsTakeTheEngineDefaults) {
  es::SortingRunConfig c;
  std::string error;
  ASSERT_TRUE(ToSortingRunConfig(Minimal(), &c, &error)) << error;
  const es::SortingRunConfig d;
  EXPECT_EQ(c.geometry.belt_velocity, d.geometry.belt_velocity);
  EXPECT_EQ(c.mass_flow, d.mass_flow);
  EXPECT_EQ(c.duration, d.duration);
  EXPECT_EQ(c.warmup, d.warmup);
  EXPECT_EQ(c.rate_sample_interval, d.rate_sample_interval);
  EXPECT_EQ(c.feed_box.min, d.feed_box.min);
  EXPECT_EQ(c.dem.time_step, d.dem.time_step);
  EXPECT_EQ(c.nozzle_count, d.nozzle_count);
  EXPECT_EQ(c.nozzle_pitch, d.nozzle_pitch);
  EXPECT_EQ(c.detection.frame_rate, d.detection.frame_rate);
  EXPECT_EQ(c.detection.camera_length, d.detection.camera_length);
  EXPECT_EQ(c.jet.outlet_diameter, d.jet.outlet_diameter);
  EXPECT_EQ(c.air_viscosity, d.air_viscosity);
  EXPECT_EQ(c.threads, 0) << "0 = the worker's cores, decided by the job";
  EXPECT_EQ(c.model, es::SortingModelKind::kLineScan);
  EXPECT_EQ(c.valves.mode, es::ValveMode::kLagged);
  EXPECT_EQ(c.valves.open_lag, 5e-3);
  EXPECT_EQ(c.valves.lagged_overlap, es::LaggedOverlap::kNarrow);  // PHYSICS.md §5 by default
  EXPECT_EQ(c.containers, es::ContainerModel::kCapturePlanes);
  // Classes from the materials; default feed: every material in equal shares.
  ASSERT_EQ(c.materials.size(), 2u);
  EXPECT_FALSE(c.materials[0].reject);
  EXPECT_TRUE(c.materials[1].reject);
  EXPECT_EQ(c.materials[1].pair_code, "SB");
  EXPECT_EQ(c.materials[1].mass_fraction, 0.5);
  EXPECT_EQ(c.materials[1].library.templates.size(), 14u);
  // ARRANGEMENT_MODE_UNSPECIFIED = OPTIMISE from the seed's initial arrangement; the
  // warm-up arrangement: accept opening under the drag-free landing point at the belt
  // velocity, 1.1 sqrt(2 0.15 / 9.81) = 0.1923618 m.
  EXPECT_EQ(c.arrangement_source, es::ArrangementSource::kOptimiseAtMeasuredVelocity);
  EXPECT_EQ(c.arrangement.nozzle.x, 0.004);
  EXPECT_EQ(c.arrangement.nozzle.jet_angle_deg, 29.6);
  EXPECT_EQ(c.arrangement.reject.opening_angle_deg, 60.4);
  EXPECT_NEAR(c.arrangement.accept_x, 0.1923618, 1e-7);
  EXPECT_EQ(c.arrangement.activation_x, kWarmupActivationX);
  EXPECT_EQ(c.arrangement.activation_duration, kWarmupActivationDuration);
  EXPECT_EQ(c.adjustment.ga.population, 300);
  EXPECT_EQ(c.adjustment.ga.max_generations, 50);
  EXPECT_EQ(c.adjustment.ga.min_generations, 30);
  EXPECT_FALSE(c.adjustment.work_precision.enabled);
  EXPECT_EQ(c.representative_pairing, engine::RepresentativePairing::kEnvelope);  // seed §5.1.1
  EXPECT_EQ(c.jet.source, engine::JetSourceModel::kChokedMomentum);
}

TEST(SortingConvert, OptimiserPairingAndLiftAreMappedAndSpelledOut) {
  v1::Scenario s = Minimal();
  v1::AdjustmentRunRef* ref = s.mutable_sorting_run()->mutable_adjustment();
  ref->set_representative_pairing(v1::REPRESENTATIVE_PAIRING_PHYSICAL);
  ref->set_clearance(0.012);
  ref->set_opening_margin(0.008);
  s.mutable_jet()->mutable_analytic_twin_jet()->set_source(v1::JET_SOURCE_INCOMPRESSIBLE_GAUGE);
  es::SortingRunConfig c;
  std::string error;
  ASSERT_TRUE(ToSortingRunConfig(s, &c, &error)) << error;
  EXPECT_EQ(c.representative_pairing, engine::RepresentativePairing::kPhysical);
  EXPECT_EQ(c.adjustment.clearance, 0.012);
  EXPECT_EQ(c.adjustment.opening_margin, 0.008);
  EXPECT_EQ(c.jet.source, engine::JetSourceModel::kIncompressibleGauge);
  const v1::Scenario effective = FromSortingRunConfig(c, s);
  EXPECT_EQ(effective.sorting_run().adjustment().representative_pairing(), v1::REPRESENTATIVE_PAIRING_PHYSICAL);
  EXPECT_EQ(effective.sorting_run().adjustment().clearance(), 0.012);
  EXPECT_EQ(effective.sorting_run().adjustment().opening_margin(), 0.008);
  EXPECT_EQ(effective.jet().analytic_twin_jet().source(), v1::JET_SOURCE_INCOMPRESSIBLE_GAUGE);
  es::SortingRunConfig again;
  ASSERT_TRUE(ToSortingRunConfig(effective, &again, &error)) << error;
  EXPECT_EQ(again.representative_pairing, c.representative_pairing);
  EXPECT_EQ(again.adjustment.clearance, 0.012);
}

TEST(SortingConvert, SmallSortingIsMappedFieldByField) {
  es::SortingRunConfig c;
  std::string error;
  ASSERT_TRUE(ToSortingRunConfig(LoadScenario("small_sorting.json"), &c, &error)) << error;
  EXPECT_EQ(c.seed, 7u);
  EXPECT_EQ(c.geometry.belt_velocity, 1.1);
  EXPECT_EQ(c.geometry.chute_lower_edge_x, -0.15);
  EXPECT_EQ(c.mass_flow, 0.05);
  EXPECT_EQ(c.dem.time_step, 2.5e-5);
  EXPECT_EQ(c.duration, 1.2);
  EXPECT_EQ(c.warmup, 0.5);
  EXPECT_EQ(c.rate_sample_interval, 0.02);
  EXPECT_EQ(c.feed_box.min, Eigen::Vector3d(-0.26, 0.04, 0.14));
  EXPECT_EQ(c.feed_box.max, Eigen::Vector3d(-0.19, 0.10, 0.22));
  EXPECT_EQ(c.model, es::SortingModelKind::kTracking);
  EXPECT_EQ(c.valves.mode, es::ValveMode::kInstantaneous);
  EXPECT_EQ(c.materials[0].library.density, 2541);
  EXPECT_EQ(c.materials[1].library.density, 2565);
  EXPECT_EQ(c.adjustment.ga.population, 40);
  EXPECT_EQ(c.adjustment.ga.max_generations, 12);
  EXPECT_EQ(c.adjustment.ga.min_generations, 12) << "lowered to max_generations";
}

TEST(SortingConvert, ExplicitArrangementDetectionJetAndAir) {
  v1::Scenario s = Minimal();
  v1::SortingRun* r = s.mutable_sorting_run();
  r->set_arrangement(v1::ARRANGEMENT_MODE_EXPLICIT);
  v1::SortingArrangement* a = r->mutable_explicit_arrangement();
  a->set_nozzle_x(0.006);
  a->set_jet_angle_deg(31);
  a->set_reject_x(0.15);
  a->set_opening_angle_deg(55);
  a->set_accept_x(0.22);
  a->set_activation_x(0.04);
  a->set_activation_duration(4.4e-3);
  r->mutable_detection()->set_frame_rate(400);
  r->mutable_detection()->set_max_nozzles(2);
  r->mutable_detection()->set_mean_particle_velocity(1.05);
  r->set_drag_area(v1::DRAG_AREA_EQUIVALENT_SPHERE);
  r->set_permanently_open(true);
  r->set_containers(v1::CONTAINER_MODEL_WALLED);
  s.mutable_sorter()->mutable_nozzle_bar()->set_nozzle_count(40);
  s.mutable_sorter()->mutable_nozzle_bar()->set_z(-0.02);
  s.mutable_sorter()->mutable_nozzle_bar()->set_outlet_diameter(2e-3);
  s.mutable_sorter()->mutable_reject_container()->set_opening_length(0.07);
  s.mutable_sorter()->mutable_accept_container()->set_z(-0.2);
  s.mutable_jet()->mutable_analytic_twin_jet()->set_supply_pressure_gauge(2e5);
  s.mutable_air()->set_density(1.1);
  s.mutable_sorting()->set_close_lag(3e-3);
  s.mutable_sorting()->set_lagged_overlap(v1::LAGGED_OVERLAP_MERGE);
  es::SortingRunConfig c;
  std::string error;
  ASSERT_TRUE(ToSortingRunConfig(s, &c, &error)) << error;
  EXPECT_EQ(c.arrangement_source, es::ArrangementSource::kExplicit);
  EXPECT_EQ(c.arrangement.nozzle.x, 0.006);
  EXPECT_EQ(c.arrangement.nozzle.z, -0.02);
  EXPECT_EQ(c.arrangement.nozzle.jet_angle_deg, 31);
  EXPECT_EQ(c.arrangement.reject.x, 0.15);
  EXPECT_EQ(c.arrangement.reject.opening_angle_deg, 55);
  EXPECT_EQ(c.arrangement.reject.opening_length, 0.07);
  EXPECT_EQ(c.arrangement.accept.z, -0.2);
  EXPECT_EQ(c.arrangement.accept_x, 0.22);
  EXPECT_EQ(c.arrangement.activation_x, 0.04);
  EXPECT_EQ(c.arrangement.activation_duration, 4.4e-3);
  EXPECT_EQ(c.detection.frame_rate, 400);
  EXPECT_EQ(c.detection.max_nozzles, 2);
  EXPECT_EQ(c.detection.mean_particle_velocity, 1.05);
  EXPECT_EQ(c.drag_area, es::DragAreaKind::kEquivalentSphere);
  EXPECT_TRUE(c.valves.permanently_open);
  EXPECT_EQ(c.valves.close_lag, 3e-3);
  EXPECT_EQ(c.valves.lagged_overlap, es::LaggedOverlap::kMerge);
  EXPECT_EQ(c.nozzle_count, 40);
  EXPECT_EQ(c.jet.outlet_diameter, 2e-3);
  EXPECT_EQ(c.jet.supply_pressure_gauge, 2e5);
  EXPECT_EQ(c.air_density, 1.1);

  // The effective scenario spells it all out and maps back to the same config.
  const v1::Scenario effective = FromSortingRunConfig(c, s);
  EXPECT_EQ(effective.sorting_run().explicit_arrangement().reject_x(), 0.15);
  EXPECT_FALSE(effective.sorting_run().has_adjustment());
  EXPECT_EQ(effective.sorting_run().feed(1).clump_library(), "sand_lime_brick");
  EXPECT_EQ(effective.sorting_run().dem().pairs_size(), 7);
  // The jet's source is spelled out, its derived exit velocity not (given, it would override
  // the source and its equivalent diameter).
  EXPECT_EQ(effective.jet().analytic_twin_jet().source(), v1::JET_SOURCE_CHOKED_MOMENTUM);
  EXPECT_FALSE(effective.jet().analytic_twin_jet().has_exit_velocity());
  es::SortingRunConfig again;
  ASSERT_TRUE(ToSortingRunConfig(effective, &again, &error)) << error;
  EXPECT_EQ(again.arrangement.accept_x, 0.22);
  EXPECT_EQ(effective.sorting().lagged_overlap(), v1::LAGGED_OVERLAP_MERGE);
  EXPECT_EQ(again.valves.lagged_overlap, es::LaggedOverlap::kMerge);
  EXPECT_EQ(c.containers, es::ContainerModel::kWalled);
  EXPECT_EQ(effective.sorting_run().containers(), v1::CONTAINER_MODEL_WALLED);
  EXPECT_EQ(again.containers, es::ContainerModel::kWalled);
  EXPECT_EQ(again.jet.exit_velocity, 0.0);
  EXPECT_EQ(again.jet.source, c.jet.source);
}

TEST(SortingConvert, ParticlesByFeedMaterial) {
  v1::Scenario s = Minimal();
  v1::SortingRun* r = s.mutable_sorting_run();
  r->set_mass_flow(0);
  v1::SortingParticle* p = r->add_particles();
  p->set_material("sand_lime_brick");
  p->set_template_index(3);
  p->mutable_position()->set_x(-0.03);
  p->mutable_velocity()->set_x(1.1);
  es::SortingRunConfig c;
  std::string error;
  ASSERT_TRUE(ToSortingRunConfig(s, &c, &error)) << error;
  ASSERT_EQ(c.particles.size(), 1u);
  EXPECT_EQ(c.particles[0].material, 1);
  EXPECT_EQ(c.particles[0].template_index, 3);
  EXPECT_EQ(c.particles[0].position, Eigen::Vector3d(-0.03, 0, 0));
  EXPECT_EQ(c.particles[0].velocity, Eigen::Vector3d(1.1, 0, 0));
  EXPECT_EQ(c.mass_flow, 0.0);
}

TEST(SortingConvert, RefusalsNameTheField) {
  es::SortingRunConfig c;
  std::string error;
  v1::Scenario transport = Minimal();
  transport.mutable_transport();
  EXPECT_FALSE(ToSortingRunConfig(transport, &c, &error));
  EXPECT_NE(error.find("not a `sorting` scenario"), std::string::npos) << error;

  v1::Scenario unfed = Minimal();
  v1::TransportFeed* f = unfed.mutable_sorting_run()->add_feed();
  f->set_material("brick");
  f->set_mass_fraction(1);
  unfed.mutable_sorting_run()->add_particles()->set_material("sand_lime_brick");
  EXPECT_FALSE(ToSortingRunConfig(unfed, &c, &error));
  EXPECT_EQ(error, "sorting_run.particles[0].material: \"sand_lime_brick\" is not fed");

  v1::Scenario library = Minimal();
  v1::TransportFeed* g = library.mutable_sorting_run()->add_feed();
  g->set_material("brick");
  g->set_mass_fraction(1);
  g->set_clump_library("marble");
  EXPECT_FALSE(ToSortingRunConfig(library, &c, &error));
  EXPECT_EQ(error.rfind("sorting_run.feed[0].clump_library: ", 0), 0u) << error;
}

TEST(SortingResultConvert, FieldForField) {
  es::SortingRunResult r;
  r.summary.belt_velocity = 1.1;
  r.summary.model = "tracking";
  r.summary.valve_mode = "lagged";
  r.summary.measured_particle_velocity = 1.04;
  r.summary.arrangement.nozzle.x = 0.006;
  r.summary.arrangement.reject.opening_angle_deg = 58.5;
  r.summary.arrangement.accept_x = 0.21;
  r.summary.arrangement.activation_duration = 4.4e-3;
  r.summary.arrangement_optimised = true;
  r.summary.activations = 1234;
  r.summary.narrowed = 56;
  r.summary.sphere_steps = 1LL << 40;
  es::RateRow rate;
  rate.particle_class = "reject";
  rate.with_fate = 100;
  rate.correct = 93;
  rate.rate = 0.93;
  rate.rate_lo = 0.862;
  rate.rate_hi = 0.966;
  r.rates.push_back(rate);
  es::RateSampleRow sample;
  sample.time = 1.5;
  sample.tnr = std::numeric_limits<double>::quiet_NaN();
  sample.activations = 7;
  r.rate_series.push_back(sample);
  es::ParticleFateRow fate;
  fate.particle = 42;
  fate.material = "sand_lime_brick";
  fate.reject = true;
  fate.fate = "reject_container";
  fate.commands = 2;
  fate.edge_velocity = 1.07;
  r.fates.push_back(fate);
  for (int i = 0; i < 5; ++i) {
    es::NozzleLogRow row;
    row.nozzle = i;
    row.particle = 42;
    row.issued_at = 0.1 * i;
    row.requested_start = 0.1 * i + 0.01;
    row.effective_start = 0.1 * i + 0.011;
    row.narrowed = i == 2;
    row.blocked = i == 3;
    row.merged = i == 4;
    r.nozzle_log.push_back(row);
  }

  const v1::SortingResult out = ToSortingResult(r);
  ASSERT_EQ(out.summary_size(), 1);
  const v1::SortingSummaryRow& s = out.summary(0);
  EXPECT_EQ(s.belt_velocity(), 1.1);
  EXPECT_EQ(s.model(), "tracking");
  EXPECT_EQ(s.valve_mode(), "lagged");
  EXPECT_EQ(s.measured_particle_velocity(), 1.04);
  EXPECT_EQ(s.nozzle_x(), 0.006);
  EXPECT_EQ(s.opening_angle_deg(), 58.5);
  EXPECT_EQ(s.accept_x(), 0.21);
  EXPECT_EQ(s.activation_duration(), 4.4e-3);
  EXPECT_TRUE(s.arrangement_optimised());
  EXPECT_EQ(s.activations(), 1234);
  EXPECT_EQ(s.narrowed(), 56);
  EXPECT_EQ(s.sphere_steps(), 1LL << 40);
  ASSERT_EQ(out.rates_size(), 1);
  EXPECT_EQ(out.rates(0).particle_class(), "reject");
  EXPECT_EQ(out.rates(0).correct(), 93);
  EXPECT_EQ(out.rates(0).rate_lo(), 0.862);
  ASSERT_EQ(out.rate_series_size(), 1);
  EXPECT_TRUE(std::isnan(out.rate_series(0).tnr()));
  EXPECT_EQ(out.rate_series(0).activations(), 7);
  ASSERT_EQ(out.fates_size(), 1);
  EXPECT_EQ(out.fates(0).particle(), 42u);
  EXPECT_EQ(out.fates(0).fate(), "reject_container");
  EXPECT_EQ(out.fates(0).commands(), 2);
  EXPECT_EQ(out.fates(0).edge_velocity(), 1.07);
  EXPECT_EQ(out.nozzle_log_rows(), 5) << "the log itself is not in the message";

  google::protobuf::RepeatedPtrField<v1::NozzleLogRow> block;
  NozzleLogBlock(r.nozzle_log, 3, 10, &block);  // clamped to the end
  ASSERT_EQ(block.size(), 2);
  EXPECT_EQ(block[0].nozzle(), 3);
  EXPECT_TRUE(block[0].blocked());
  EXPECT_TRUE(block[1].merged());
  EXPECT_EQ(block[1].effective_start(), 0.1 * 4 + 0.011);
  NozzleLogBlock(r.nozzle_log, 0, 2, &block);  // cleared first
  ASSERT_EQ(block.size(), 2);
  EXPECT_EQ(block[1].requested_start(), 0.1 + 0.01);
  NozzleLogBlock(r.nozzle_log, 7, 2, &block);
  EXPECT_EQ(block.size(), 0);
}

// Scenario.jet.grid_file: the worker reads the HDF5 grid field and hands it to the engine,
// which then blows that field (here uniform 50 m/s along the axis) instead of the analytic one.
TEST(SortingConvert, GridFileBecomesTheEnginesSingleNozzleField) {
  const std::string path = ::testing::TempDir() + "/uniform_grid_field.h5";
  storage::GridFieldRecord record;
  record.x = {0.0, 0.1};
  record.y = {-0.0025, 0.0025};
  record.z = {-0.01, 0.01};
  for (int n = 0; n < 8; ++n) record.u.insert(record.u.end(), {50.0, 0.0, 0.0});
  record.source = "test: uniform";
  ASSERT_TRUE(storage::WriteGridFieldFile(path, record).ok());
  v1::Scenario s = Minimal();
  s.mutable_jet()->set_grid_file(path);
  es::SortingRunConfig c;
  std::string error;
  ASSERT_TRUE(ToSortingRunConfig(s, &c, &error, AssetPolicy::LocalFiles())) << error;
  ASSERT_NE(c.field, nullptr);
  Eigen::Vector3d u;
  ASSERT_TRUE(c.field->Velocity(Eigen::Vector3d(0.05, 0.0, 0.0), &u));
  EXPECT_DOUBLE_EQ(u.x(), 50.0);
  EXPECT_FALSE(c.field->Velocity(Eigen::Vector3d(0.2, 0.0, 0.0), &u));  // outside the grid: no air

  s.mutable_jet()->set_grid_file(::testing::TempDir() + "/no_such_field.h5");
  EXPECT_FALSE(ToSortingRunConfig(s, &c, &error, AssetPolicy::LocalFiles()));
  EXPECT_NE(error.find("jet.grid_file"), std::string::npos) << error;
  // A worker without an asset folder opens no path a scenario names (scenario/asset_policy.h).
  s.mutable_jet()->set_grid_file(path);
  EXPECT_FALSE(ToSortingRunConfig(s, &c, &error));
  EXPECT_NE(error.find("jet.grid_file: server file paths are not accepted"), std::string::npos) << error;
  // The same field as a tenant's asset: found only where the worker fetched it.
  s.mutable_jet()->clear_grid_file();
  const std::string digest = "sha256:" + std::string(64, 'a');
  s.mutable_jet()->set_grid_asset(digest);
  EXPECT_FALSE(ToSortingRunConfig(s, &c, &error));
  EXPECT_NE(error.find("jet.grid_asset: asset " + digest + " was not fetched for this run"), std::string::npos) << error;
  AssetPolicy fetched;
  fetched.fetched[digest] = path;
  es::SortingRunConfig from_asset;
  ASSERT_TRUE(ToSortingRunConfig(s, &from_asset, &error, fetched)) << error;
  ASSERT_NE(from_asset.field, nullptr);
  ASSERT_TRUE(from_asset.field->Velocity(Eigen::Vector3d(0.05, 0.0, 0.0), &u));
  EXPECT_DOUBLE_EQ(u.x(), 50.0);
}

}  // namespace
}  // namespace sorter::worker

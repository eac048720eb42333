#include "scenario/transport_convert.h"

#include "engine/dem/transport/builtin_clump_libraries.h"
#include "scenario/dem_settings_convert.h"

namespace sorter::scenario {
namespace {

#define SORTER_OR(msg, field, fallback) ((msg).has_##field() ? (msg).field() : (fallback))

Eigen::Vector3d ToVector(const v1::Vector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

void SetVector(const Eigen::Vector3d& v, v1::Vector3* out) {
  out->set_x(v.x());
  out->set_y(v.y());
  out->set_z(v.z());
}

const v1::Material* FindMaterial(const v1::Scenario& s, const std::string& name) {
  for (const v1::Material& m : s.materials()) {
    if (m.name() == name) return &m;
  }
  return nullptr;
}

}  // namespace

std::string DefaultPairCode(const std::string& library) {
  if (library == "brick") return "B";
  if (library == "sand_lime_brick") return "SB";
  return "";
}

engine::geometry::SorterSceneGeometryConfig SorterGeometryOf(const v1::Scenario& s) {
  engine::geometry::SorterSceneGeometryConfig g;
  const v1::Belt& belt = s.sorter().belt();
  g.belt_length = SORTER_OR(belt, length, g.belt_length);
  g.belt_width = SORTER_OR(belt, width, g.belt_width);
  g.side_wall_height = SORTER_OR(belt, side_wall_height, g.side_wall_height);
  g.belt_material = "CB";
  g.wall_material = "SW";
  const v1::Chute& ch = s.sorter().chute();
  g.chute_length = SORTER_OR(ch, length, g.chute_length);
  g.chute_angle_deg = SORTER_OR(ch, angle_deg, g.chute_angle_deg);
  g.chute_lower_edge_x = SORTER_OR(ch, lower_edge_x, g.chute_lower_edge_x);
  g.chute_lower_edge_z = SORTER_OR(ch, lower_edge_z, g.chute_lower_edge_z);
  return g;
}

v1::TransportRun EffectiveTransportFeeds(const v1::Scenario& s) {
  v1::TransportRun out;
  if (s.transport().feed_size() == 0) {
    for (const v1::Material& m : s.materials()) {
      v1::TransportFeed* f = out.add_feed();
      f->set_material(m.name());
      f->set_mass_fraction(1.0 / s.materials_size());
    }
  } else {
    *out.mutable_feed() = s.transport().feed();
  }
  for (v1::TransportFeed& f : *out.mutable_feed()) {
    if (f.clump_library().empty()) f.set_clump_library(f.material());
    if (f.pair_code().empty()) f.set_pair_code(DefaultPairCode(f.clump_library()));
  }
  return out;
}

bool ToTransportStudyConfig(const v1::Scenario& s, engine::dem::TransportStudyConfig* out, std::string* error) {
  if (s.run_case() != v1::Scenario::kTransport) {
    *error = "scenario.run: not a `transport` scenario";
    return false;
  }
  const v1::TransportRun& t = s.transport();
  engine::dem::TransportStudyConfig c;
  c.seed = SORTER_OR(s, seed, c.seed);
  c.threads = static_cast<int>(SORTER_OR(s, threads, 0u));
  c.gravity = SORTER_OR(s, gravity, c.gravity);

  c.geometry = SorterGeometryOf(s);

  if (t.belt_velocities_size() > 0) c.belt_velocities.assign(t.belt_velocities().begin(), t.belt_velocities().end());
  if (t.mass_flows_size() > 0) c.mass_flows.assign(t.mass_flows().begin(), t.mass_flows().end());

  const v1::TransportRun feeds = EffectiveTransportFeeds(s);
  c.materials.clear();
  for (int i = 0; i < feeds.feed_size(); ++i) {
    const v1::TransportFeed& f = feeds.feed(i);
    const std::string path = "transport.feed[" + std::to_string(i) + "]";
    const v1::Material* material = FindMaterial(s, f.material());
    if (material == nullptr) {
      *error = path + ".material: no scenario material \"" + f.material() + "\"";
      return false;
    }
    engine::dem::TransportMaterial m;
    m.name = f.material();
    m.pair_code = f.pair_code();
    m.mass_fraction = f.mass_fraction();
    if (const std::string e = engine::dem::LoadBuiltinClumpLibrary(f.clump_library(), &m.library); !e.empty()) {
      *error = path + ".clump_library: " + e;
      return false;
    }
    if (material->has_density()) m.library.density = material->density();
    c.materials.push_back(std::move(m));
  }

  if (!ToDemSettings(t.dem(), &c.dem, error)) {
    *error = "transport." + *error;
    return false;
  }
  c.duration = SORTER_OR(t, duration, c.duration);
  c.warmup = SORTER_OR(t, warmup, c.warmup);
  if (t.has_feed_box()) {
    c.feed_box.min = ToVector(t.feed_box().min());
    c.feed_box.max = ToVector(t.feed_box().max());
  }
  c.histogram_bins = static_cast<int>(SORTER_OR(t, histogram_bins, static_cast<uint32_t>(c.histogram_bins)));
  c.histogram_max_velocity = SORTER_OR(t, histogram_max_velocity, c.histogram_max_velocity);
  c.occupancy_window_length = SORTER_OR(t, occupancy_window_length, c.occupancy_window_length);
  c.occupancy_cell = SORTER_OR(t, occupancy_cell, c.occupancy_cell);
  c.sample_interval = SORTER_OR(t, sample_interval, c.sample_interval);
  c.snapshot_interval = SORTER_OR(t, snapshot_interval, c.snapshot_interval);
  *out = std::move(c);
  return true;
}

#undef SORTER_OR

v1::Scenario FromTransportStudyConfig(const engine::dem::TransportStudyConfig& c, const v1::Scenario& original) {
  v1::Scenario s = original;  // name, description, materials, the sorter parts DEM runs do not use
  s.clear_run();
  s.set_seed(c.seed);
  s.set_threads(static_cast<uint32_t>(c.threads));
  s.set_gravity(c.gravity);

  const engine::geometry::SorterSceneGeometryConfig& g = c.geometry;
  v1::Belt* belt = s.mutable_sorter()->mutable_belt();
  belt->set_length(g.belt_length);
  belt->set_width(g.belt_width);
  belt->set_side_wall_height(g.side_wall_height);
  v1::Chute* ch = s.mutable_sorter()->mutable_chute();
  ch->set_length(g.chute_length);
  ch->set_angle_deg(g.chute_angle_deg);
  ch->set_lower_edge_x(g.chute_lower_edge_x);
  ch->set_lower_edge_z(g.chute_lower_edge_z);

  v1::TransportRun* t = s.mutable_transport();
  for (double v : c.belt_velocities) t->add_belt_velocities(v);
  for (double m : c.mass_flows) t->add_mass_flows(m);
  const v1::TransportRun feeds = EffectiveTransportFeeds(original);
  WriteFeedRows(c.materials, feeds, t->mutable_feed(), &s);
  *t->mutable_dem() = FromDemSettings(c.dem);
  t->set_duration(c.duration);
  t->set_warmup(c.warmup);
  SetVector(c.feed_box.min, t->mutable_feed_box()->mutable_min());
  SetVector(c.feed_box.max, t->mutable_feed_box()->mutable_max());
  t->set_histogram_bins(static_cast<uint32_t>(c.histogram_bins));
  t->set_histogram_max_velocity(c.histogram_max_velocity);
  t->set_occupancy_window_length(c.occupancy_window_length);
  t->set_occupancy_cell(c.occupancy_cell);
  t->set_sample_interval(c.sample_interval);
  t->set_snapshot_interval(c.snapshot_interval);
  return s;
}

}  // namespace sorter::scenario

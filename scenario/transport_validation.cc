#include "scenario/transport_validation.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "engine/dem/contact/material_pairs.h"
#include "engine/dem/transport/transport_study.h"
#include "scenario/dem_settings_validation.h"
#include "scenario/transport_convert.h"

namespace sorter::scenario {
namespace {

// The engine's structs are the single source of defaults (header-only use: the server
// does not link the DEM library).
const engine::dem::TransportStudyConfig& Defaults() {
  static const engine::dem::TransportStudyConfig d;
  return d;
}

constexpr double kFractionTolerance = 1e-6;

std::string Join(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

bool IsBuiltinLibrary(const std::string& name) {
  for (const std::string& n : BuiltinClumpLibraryNamesForValidation()) {
    if (n == name) return true;
  }
  return false;
}

// A value of the scenario that other checks depend on: the given one when it is in
// range (an out-of-range value is reported by its own check), else the default.
double Effective(bool has, double value, const Interval& range, double fallback) {
  return has && range.Contains(value) ? value : fallback;
}

// Derived lengths to 0.1 um, so that messages do not show rounding noise.
std::string Length(double v) { return Num(std::round(v * 1e7) / 1e7); }

struct ChuteGeometry {
  double belt_length, belt_width;
  double length, angle_deg, lower_edge_x, lower_edge_z;
};

ChuteGeometry EffectiveChute(const v1::Sorter& s) {
  const auto& g = Defaults().geometry;
  ChuteGeometry out{};
  out.belt_length = Effective(s.belt().has_length(), s.belt().length(), OC(0, 10), g.belt_length);
  out.belt_width = Effective(s.belt().has_width(), s.belt().width(), OC(0, 5), g.belt_width);
  const v1::Chute& ch = s.chute();
  out.length = Effective(ch.has_length(), ch.length(), OC(0, 2), g.chute_length);
  out.angle_deg = Effective(ch.has_angle_deg(), ch.angle_deg(), OO(0, 90), g.chute_angle_deg);
  out.lower_edge_x = Effective(ch.has_lower_edge_x(), ch.lower_edge_x(), CC(-out.belt_length, 0), g.chute_lower_edge_x);
  out.lower_edge_z = Effective(ch.has_lower_edge_z(), ch.lower_edge_z(), CC(0, 1), g.chute_lower_edge_z);
  return out;
}

// Our rule for "the feed box lies above the chute": everything dropped from the box falls
// onto the chute, not past it. So the box's footprint lies inside the chute's vertical
// projection (x between the chute's upper and lower edge, y across the belt, which the
// chute spans), and the box's floor is above the chute surface at its upstream side, where
// the chute is highest under the box.
void CheckFeedBoxAboveChute(Checker& c, const std::string& p, const v1::Box& box, const ChuteGeometry& g) {
  const double tan_a = std::tan(g.angle_deg * std::numbers::pi / 180.0);
  const double x_upper = g.lower_edge_x - g.length * std::cos(g.angle_deg * std::numbers::pi / 180.0);
  const std::string where = " (the feed must fall onto the chute, x in [" + Length(x_upper) + ", " +
                            Num(g.lower_edge_x) + "] m, y in [0, " + Num(g.belt_width) + "] m)";
  if (box.min().x() < x_upper || box.max().x() > g.lower_edge_x) {
    c.Fail(Field(p, "min.x"), "box x range [" + Num(box.min().x()) + ", " + Num(box.max().x()) +
                                  "] m must lie over the chute" + where);
    return;
  }
  if (box.min().y() < 0 || box.max().y() > g.belt_width) {
    c.Fail(Field(p, "min.y"), "box y range [" + Num(box.min().y()) + ", " + Num(box.max().y()) +
                                  "] m must lie across the belt" + where);
    return;
  }
  const double chute_z = g.lower_edge_z + (g.lower_edge_x - box.min().x()) * tan_a;
  if (!(box.min().z() > chute_z)) {
    c.Fail(Field(p, "min.z"), "must be above the chute surface under the box (z = " + Length(chute_z) + " m at x = " +
                                  Num(box.min().x()) + "), got " + Num(box.min().z()));
  }
}

struct Feed {
  std::string path;  // where to report it
  std::string material, library, pair_code;
};

void CheckFeeds(Checker& c, const std::string& p, const v1::TransportRun& run, const v1::Scenario& s,
                std::vector<Feed>* feeds) {
  std::vector<std::string> names;
  for (const v1::Material& m : s.materials()) names.push_back(m.name());
  const std::string fp = Field(p, "feed");
  if (run.feed_size() == 0) {
    // Default: every scenario material, equal mass shares, library and code by name.
    for (int i = 0; i < s.materials_size(); ++i) {
      const std::string& name = s.materials(i).name();
      if (!IsBuiltinLibrary(name)) {
        c.Fail(fp, "without feed entries every material is fed from the built-in clump library of its name (" +
                       Join(BuiltinClumpLibraryNamesForValidation()) + "); material \"" + name.substr(0, 80) +
                       "\" has none: add a feed entry with clump_library");
        continue;
      }
      feeds->push_back({fp, name, name, DefaultPairCode(name)});
    }
    return;
  }
  if (!c.MaxSize(fp, run.feed_size(), kMaxTransportFeeds, "feeds")) return;
  std::set<std::string> seen;
  double sum = 0.0;
  bool fractions_ok = true;
  for (int i = 0; i < run.feed_size(); ++i) {
    const v1::TransportFeed& f = run.feed(i);
    const std::string path = Index(fp, i);
    bool ok = true;
    if (f.material().empty()) {
      c.Fail(Field(path, "material"), "required: one of the scenario materials (" + Join(names) + ")");
      ok = false;
    } else if (std::find(names.begin(), names.end(), f.material()) == names.end()) {
      c.Fail(Field(path, "material"), "must name a material of the scenario (" + Join(names) + "), got \"" +
                                          f.material().substr(0, 80) + "\"");
      ok = false;
    } else if (!seen.insert(f.material()).second) {
      c.Fail(Field(path, "material"), "\"" + f.material() + "\" is fed more than once");
      ok = false;
    }
    fractions_ok &= c.Real(Field(path, "mass_fraction"), f.mass_fraction(), OC(0, 1), "");
    sum += f.mass_fraction();
    const std::string library = f.clump_library().empty() ? f.material() : f.clump_library();
    if (!IsBuiltinLibrary(library)) {
      const std::string allowed = Join(BuiltinClumpLibraryNamesForValidation());
      if (f.clump_library().empty()) {
        if (ok) {
          c.Fail(Field(path, "clump_library"), "required: material \"" + f.material() +
                                                   "\" is not a built-in clump library name (" + allowed + ")");
        }
      } else {
        c.Fail(Field(path, "clump_library"), "unknown library \"" + library.substr(0, 80) + "\"; built-in: " + allowed);
      }
      ok = false;
    }
    std::string code = f.pair_code().empty() ? DefaultPairCode(library) : f.pair_code();
    if (!f.pair_code().empty() && !IsMaterialName(f.pair_code())) {
      c.Fail(Field(path, "pair_code"), "must match [A-Za-z0-9_-]{1,64}, got \"" + f.pair_code().substr(0, 80) + "\"");
      ok = false;
    }
    if (ok) feeds->push_back({path, f.material(), library, code});
  }
  if (fractions_ok && std::fabs(sum - 1.0) > kFractionTolerance) {
    c.Fail(fp, "mass_fraction values must sum to 1 (within 1e-6), got " + Num(sum));
  }
}

// Every contact the run can have must be in the pair table: feed with feed (each pair,
// itself included), feed with the belt "CB" and with the walls "SW" (chute, side walls).
void CheckPairs(Checker& c, const std::string& p, const std::vector<Feed>& feeds, const v1::DemSettings& dem) {
  engine::MaterialPairTable table = engine::SeedMaterialPairTable();
  for (const v1::MaterialPair& pair : dem.pairs()) table.Set(pair.a(), pair.b(), {});
  std::set<std::pair<std::string, std::string>> reported;
  auto need = [&](const Feed& f, const std::string& other, const std::string& partner) {
    engine::MaterialPairValues v;
    if (table.Lookup(f.pair_code, other, &v).ok()) return;
    if (!reported.insert(std::minmax(f.pair_code, other)).second) return;
    c.Fail(Field(p, "dem.pairs"), "a material pair is missing from the table: (" + f.pair_code + ", " + other +
                                      ") for " + f.material + " against " + partner +
                                      "; add it to dem.pairs (seed Tab. 1 has SB and B against SB, B, CB, SW)");
  };
  for (size_t i = 0; i < feeds.size(); ++i) {
    for (size_t j = i; j < feeds.size(); ++j) need(feeds[i], feeds[j].pair_code, feeds[j].material);
    need(feeds[i], "CB", "the conveyor belt");
    need(feeds[i], "SW", "the sorter walls");
  }
}

}  // namespace

const std::vector<std::string>& BuiltinClumpLibraryNamesForValidation() {
  static const std::vector<std::string> names = {"brick", "sand_lime_brick"};
  return names;
}

void CheckChute(Checker& c, const std::string& sp, const v1::Sorter& s) {
  if (s.belt().has_side_wall_height()) {
    c.Real(Field(Field(sp, "belt"), "side_wall_height"), s.belt().side_wall_height(), OC(0, 1), "m");
  }
  if (!s.has_chute()) return;
  const std::string p = Field(sp, "chute");
  const v1::Chute& ch = s.chute();
  if (ch.has_length()) c.Real(Field(p, "length"), ch.length(), OC(0, 2), "m");
  if (ch.has_angle_deg()) c.Real(Field(p, "angle_deg"), ch.angle_deg(), OO(0, 90), "deg");
  if (ch.has_lower_edge_x()) {
    const double length = EffectiveChute(s).belt_length;
    c.Real(Field(p, "lower_edge_x"), ch.lower_edge_x(), CC(-length, 0), "m (from -belt.length to the edge)");
  }
  if (ch.has_lower_edge_z()) c.Real(Field(p, "lower_edge_z"), ch.lower_edge_z(), CC(0, 1), "m");
}

void CheckTransport(Checker& c, const std::string& p, const v1::TransportRun& run, const v1::Scenario& s) {
  const std::string scenario_path = p.substr(0, p.rfind('.'));
  CheckChute(c, Field(scenario_path, "sorter"), s.sorter());
  const auto& d = Defaults();

  const std::string bv = Field(p, "belt_velocities");
  if (c.MaxSize(bv, run.belt_velocities_size(), kMaxTransportBeltVelocities, "values")) {
    for (int i = 0; i < run.belt_velocities_size(); ++i) c.Real(Index(bv, i), run.belt_velocities(i), OC(0, 10), "m/s");
  }
  const std::string mf = Field(p, "mass_flows");
  if (c.MaxSize(mf, run.mass_flows_size(), kMaxTransportMassFlows, "values")) {
    for (int i = 0; i < run.mass_flows_size(); ++i) c.Real(Index(mf, i), run.mass_flows(i), OC(0, 5), "kg/s");
  }

  std::vector<Feed> feeds;
  CheckFeeds(c, p, run, s, &feeds);
  if (run.has_dem()) CheckDemSettings(c, Field(p, "dem"), run.dem());
  CheckPairs(c, p, feeds, run.dem());

  bool duration_ok = true;
  if (run.has_duration()) duration_ok = c.Real(Field(p, "duration"), run.duration(), OC(0, 600), "s");
  const double duration = duration_ok && run.has_duration() ? run.duration() : d.duration;
  if (run.has_warmup() || run.has_duration()) {
    const double warmup = run.has_warmup() ? run.warmup() : d.warmup;
    Interval iv = CO(0, duration);
    const std::string what = run.has_warmup() ? "s" : "s (the default warmup 1.5 s needs a longer duration)";
    c.Real(Field(p, "warmup"), warmup, iv, what.c_str());
  }
  if (run.has_feed_box()) {
    const std::string bp = Field(p, "feed_box");
    Checker box_checker;
    CheckBox(box_checker, bp, run.feed_box());
    if (box_checker.Result().ok()) {
      CheckFeedBoxAboveChute(c, bp, run.feed_box(), EffectiveChute(s.sorter()));
    } else {
      CheckBox(c, bp, run.feed_box());
    }
  }
  if (run.has_histogram_bins()) c.Int(Field(p, "histogram_bins"), run.histogram_bins(), 1, 1000);
  if (run.has_histogram_max_velocity()) {
    c.Real(Field(p, "histogram_max_velocity"), run.histogram_max_velocity(), OC(0, 100), "m/s");
  }
  const ChuteGeometry g = EffectiveChute(s.sorter());
  if (run.has_occupancy_window_length()) {
    c.Real(Field(p, "occupancy_window_length"), run.occupancy_window_length(), OC(0, g.belt_length),
           "m (up to sorter.belt.length)");
  }
  if (run.has_occupancy_cell()) c.Real(Field(p, "occupancy_cell"), run.occupancy_cell(), CC(1e-5, 0.01), "m");
  bool sample_ok = true;
  if (run.has_sample_interval()) {
    sample_ok = c.Real(Field(p, "sample_interval"), run.sample_interval(), CC(1e-4, duration), "s (up to duration)");
  }
  if (run.has_snapshot_interval()) {
    c.Real(Field(p, "snapshot_interval"), run.snapshot_interval(), CC(0, duration), "s (up to duration)");
  }

  // Output sizes (see the limits in the header), from the effective values.
  const double points = static_cast<double>(run.belt_velocities_size() > 0 ? run.belt_velocities_size()
                                                                           : static_cast<int>(d.belt_velocities.size())) *
                        static_cast<double>(run.mass_flows_size() > 0 ? run.mass_flows_size()
                                                                      : static_cast<int>(d.mass_flows.size()));
  const double materials = static_cast<double>(std::max<size_t>(feeds.size(), 1));
  const double sample = sample_ok && run.has_sample_interval() ? run.sample_interval() : d.sample_interval;
  const double time_rows = points * std::ceil(duration / sample) * (materials + 1);
  if (time_rows > kMaxTransportTimeRows) {
    c.Fail(Field(p, "sample_interval"), "the time series would have " + Num(time_rows) + " rows, at most " +
                                            Num(kMaxTransportTimeRows) +
                                            ": raise sample_interval, shorten duration or run fewer points");
  }
  const double bins = run.has_histogram_bins() ? run.histogram_bins() : d.histogram_bins;
  if (points * materials * bins > kMaxTransportHistogramRows) {
    c.Fail(Field(p, "histogram_bins"), "the histogram would have " + Num(points * materials * bins) +
                                           " rows, at most " + Num(kMaxTransportHistogramRows));
  }
  const double window = Effective(run.has_occupancy_window_length(), run.occupancy_window_length(),
                                  OC(0, g.belt_length), d.occupancy_window_length);
  const double cell = Effective(run.has_occupancy_cell(), run.occupancy_cell(), CC(1e-5, 0.01), d.occupancy_cell);
  const double cells = std::ceil(window / cell) * std::ceil(g.belt_width / cell);
  if (cells > kMaxOccupancyCells) {
    c.Fail(Field(p, "occupancy_cell"), "the occupancy raster would have " + Num(cells) + " cells, at most " +
                                           Num(kMaxOccupancyCells) + ": use a larger cell or a shorter window");
  }
}

}  // namespace sorter::scenario

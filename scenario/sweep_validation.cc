#include "scenario/sweep_validation.h"

#include <set>

#include "scenario/scenario_validation.h"

namespace sorter::scenario {
namespace {

constexpr size_t kMaxMixtureLabelChars = 64;
constexpr size_t kMaxChildLabelChars = 200;  // JobSpec.label
// Failing points named by index in the error, beyond the first one described in full.
constexpr int kMaxListedFailingPoints = 10;

bool IsMixtureLabel(const std::string& s) {
  if (s.empty() || s.size() > kMaxMixtureLabelChars) return false;
  for (char ch : s) {
    const bool ok = (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_' ||
                    ch == ':' || ch == '.' || ch == '-';
    if (!ok) return false;
  }
  return true;
}

}  // namespace

void CheckSweep(Checker& c, const std::string& p, const v1::SweepRun& sweep, const v1::Scenario& /*scenario*/) {
  const std::string bv = Field(p, "belt_velocities");
  if (c.MaxSize(bv, sweep.belt_velocities_size(), kMaxSweepAxisValues, "values")) {
    for (int i = 0; i < sweep.belt_velocities_size(); ++i) {
      c.Real(Index(bv, i), sweep.belt_velocities(i), OC(0, 10), "m/s");
    }
  }
  const std::string mf = Field(p, "mass_flows");
  if (c.MaxSize(mf, sweep.mass_flows_size(), kMaxSweepAxisValues, "values")) {
    for (int i = 0; i < sweep.mass_flows_size(); ++i) c.Real(Index(mf, i), sweep.mass_flows(i), CC(0, 5), "kg/s");
  }
  const std::string mx = Field(p, "mixtures");
  if (c.MaxSize(mx, sweep.mixtures_size(), kMaxSweepAxisValues, "mixtures")) {
    std::set<std::string> labels;
    for (int i = 0; i < sweep.mixtures_size(); ++i) {
      const v1::SweepMixture& m = sweep.mixtures(i);
      const std::string mp = Index(mx, i);
      if (!IsMixtureLabel(m.label())) {
        c.Fail(Field(mp, "label"), "must match [A-Za-z0-9_:.-]{1,64}, got \"" + m.label().substr(0, 80) + "\"");
      } else if (!labels.insert(m.label()).second) {
        c.Fail(Field(mp, "label"), "must be unique in the sweep (it names the rows), \"" + m.label() + "\" repeats");
      }
      // The components themselves are checked with each child, as its sorting run's feed.
      if (m.feed_size() == 0) {
        c.Fail(Field(mp, "feed"), "at least 1 component is required");
      } else {
        c.MaxSize(Field(mp, "feed"), m.feed_size(), kMaxSweepMixtureFeeds, "components");
      }
    }
  }
  const std::string md = Field(p, "models");
  if (c.MaxSize(md, sweep.models_size(), kMaxSweepAxisValues, "values")) {
    for (int i = 0; i < sweep.models_size(); ++i) {
      c.Enum(Index(md, i), sweep.models(i), v1::SortingModel_descriptor(), /*required=*/true);
    }
  }
  const std::string vm = Field(p, "valve_modes");
  if (c.MaxSize(vm, sweep.valve_modes_size(), kMaxSweepAxisValues, "values")) {
    for (int i = 0; i < sweep.valve_modes_size(); ++i) {
      c.Enum(Index(vm, i), sweep.valve_modes(i), v1::ValveMode_descriptor(), /*required=*/true);
    }
  }
  if (sweep.belt_velocities_size() == 0 && sweep.mass_flows_size() == 0 && sweep.mixtures_size() == 0 &&
      sweep.models_size() == 0 && sweep.valve_modes_size() == 0) {
    c.Fail(p, "the grid is empty: at least one of belt_velocities, mass_flows, mixtures, models, valve_modes must "
              "list values (a single run is a sorting_run job)");
  }
}

v1::JobSpec SweepChildJobSpec(const v1::JobSpec& spec, const SweepPoint& point) {
  v1::JobSpec child;
  *child.mutable_scenario() = SweepChildScenario(spec.scenario(), point);
  child.set_priority(spec.priority());
  const std::string label = "point " + std::to_string(point.index) + ": " + DescribeSweepPoint(point);
  child.set_label(label.substr(0, kMaxChildLabelChars));
  return child;
}

Status ExpandSweepJob(const v1::JobSpec& spec, int max_points, std::vector<SweepChild>* children) {
  children->clear();
  const Status s = ForEachSweepChild(spec, max_points, [children](const SweepPoint& point, const v1::JobSpec& child) {
    children->push_back({point, child});
  });
  if (!s.ok()) children->clear();
  return s;
}

Status ForEachSweepChild(const v1::JobSpec& spec, int max_points,
                         const std::function<void(const SweepPoint&, const v1::JobSpec&)>& each) {
  const std::string path = "spec.scenario.sweep";
  const v1::Scenario& scenario = spec.scenario();
  const SweepAxes axes = AxesOf(scenario.sweep());
  const uint64_t count = axes.Points();
  if (max_points < 1 || count > static_cast<uint64_t>(max_points)) {
    return Status::InvalidArgument(path + ": the grid has " + std::to_string(count) + " points (" + axes.ToString() +
                                   "), more than this server's limit of " + std::to_string(max_points) +
                                   " points (--max-sweep-points)");
  }

  const std::vector<SweepPoint> points = ExpandSweepPoints(scenario);
  int failing = 0;
  std::string first_error, listed;
  for (const SweepPoint& point : points) {
    // One child at a time: a sweep of 500 points over a large base never holds 500 copies.
    const v1::JobSpec child = SweepChildJobSpec(spec, point);
    // Each child is validated as the sorting job it will run as: ValidateJobSpec sends its
    // sorting_run through the scenario dispatch to the sorting kind's CheckSorting
    // (sorting_validation.h), with everything the sweep shares with its children.
    if (Status s = ValidateJobSpec(child); !s.ok()) {
      if (failing == 0) {
        first_error = "point " + std::to_string(point.index) + " (" + DescribeSweepPoint(point) +
                      ") is not a valid sorting run: " + s.message();
      } else if (failing <= kMaxListedFailingPoints) {
        listed += (listed.empty() ? "" : ", ") + std::to_string(point.index);
      }
      ++failing;
      continue;
    }
    if (failing == 0) each(point, child);
  }
  if (failing > 0) {
    std::string msg = path + ": " + first_error;
    if (failing > 1) {
      msg += " (" + std::to_string(failing) + " of " + std::to_string(count) + " points fail; also points " + listed +
             (failing - 1 > kMaxListedFailingPoints ? ", ..." : "") + ")";
    }
    return Status::InvalidArgument(msg);
  }
  return Status::Ok();
}

}  // namespace sorter::scenario

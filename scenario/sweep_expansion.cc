#include "scenario/sweep_expansion.h"

#include <cctype>
#include <cstdio>
#include <limits>

#include "engine/sorting/run/sorting_config.h"

namespace sorter::scenario {

double DefaultSortingBeltVelocity() { return engine::sorting::SortingRunConfig{}.geometry.belt_velocity; }
double DefaultSortingMassFlow() { return engine::sorting::SortingRunConfig{}.mass_flow; }
uint64_t DefaultScenarioSeed() { return engine::sorting::SortingRunConfig{}.seed; }

namespace {

constexpr uint64_t kGoldenGamma = 0x9E3779B97F4A7C15ull;

// SplitMix64's output function (Steele, Lea, Flood 2014).
uint64_t Mix(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

uint64_t AxisSize(int n) { return n > 0 ? static_cast<uint64_t>(n) : 1; }

uint64_t SaturatingMul(uint64_t a, uint64_t b) {
  if (a != 0 && b > std::numeric_limits<uint64_t>::max() / a) return std::numeric_limits<uint64_t>::max();
  return a * b;
}

std::string Lower(const std::string& s) {
  std::string out = s;
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string Shortest(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

uint64_t SweepAxes::Points() const {
  uint64_t n = 1;
  for (uint64_t axis : {belt_velocities, mass_flows, mixtures, models, valve_modes}) n = SaturatingMul(n, axis);
  return n;
}

std::string SweepAxes::ToString() const {
  return "belt_velocities " + std::to_string(belt_velocities) + " × mass_flows " + std::to_string(mass_flows) +
         " × mixtures " + std::to_string(mixtures) + " × models " + std::to_string(models) + " × valve_modes " +
         std::to_string(valve_modes);
}

SweepAxes AxesOf(const v1::SweepRun& sweep) {
  SweepAxes a;
  a.belt_velocities = AxisSize(sweep.belt_velocities_size());
  a.mass_flows = AxisSize(sweep.mass_flows_size());
  a.mixtures = AxisSize(sweep.mixtures_size());
  a.models = AxisSize(sweep.models_size());
  a.valve_modes = AxisSize(sweep.valve_modes_size());
  return a;
}

uint64_t SweepChildSeed(uint64_t scenario_seed, uint64_t index) {
  return Mix(scenario_seed + (index + 1) * kGoldenGamma);  // unsigned: wraps modulo 2^64
}

std::vector<SweepPoint> ExpandSweepPoints(const v1::Scenario& scenario) {
  const v1::SweepRun& sweep = scenario.sweep();
  const v1::SortingRun& base = sweep.base();
  const uint64_t seed = scenario.has_seed() ? scenario.seed() : DefaultScenarioSeed();
  const SweepAxes axes = AxesOf(sweep);

  std::vector<SweepPoint> points;
  points.reserve(static_cast<size_t>(axes.Points()));
  // Nested loops in the documented order: the innermost axis varies fastest.
  for (uint64_t v = 0; v < axes.belt_velocities; ++v) {
    for (uint64_t m = 0; m < axes.mass_flows; ++m) {
      for (uint64_t x = 0; x < axes.mixtures; ++x) {
        for (uint64_t d = 0; d < axes.models; ++d) {
          for (uint64_t l = 0; l < axes.valve_modes; ++l) {
            SweepPoint p;
            p.index = static_cast<int>(points.size());
            const int iv = static_cast<int>(v), im = static_cast<int>(m), ix = static_cast<int>(x);
            const int id = static_cast<int>(d), il = static_cast<int>(l);
            p.belt_velocity = sweep.belt_velocities_size() > 0 ? sweep.belt_velocities(iv)
                              : base.has_belt_velocity()       ? base.belt_velocity()
                                                               : DefaultSortingBeltVelocity();
            p.mass_flow = sweep.mass_flows_size() > 0 ? sweep.mass_flows(im)
                          : base.has_mass_flow()      ? base.mass_flow()
                                                      : DefaultSortingMassFlow();
            if (sweep.mixtures_size() > 0) {
              p.mixture_index = ix;
              p.mixture = sweep.mixtures(ix).label();
            }
            p.model = sweep.models_size() > 0 ? sweep.models(id) : scenario.sorting().model();
            p.valve_mode = sweep.valve_modes_size() > 0 ? sweep.valve_modes(il) : scenario.sorting().valve_mode();
            p.seed = SweepChildSeed(seed, static_cast<uint64_t>(p.index));
            points.push_back(std::move(p));
          }
        }
      }
    }
  }
  return points;
}

v1::Scenario SweepChildScenario(const v1::Scenario& scenario, const SweepPoint& point) {
  const v1::SweepRun& sweep = scenario.sweep();
  v1::Scenario child = scenario;
  // Replacing the oneof drops the child's copy of the sweep, so children stay small.
  v1::SortingRun run = sweep.base();
  if (sweep.belt_velocities_size() > 0) run.set_belt_velocity(point.belt_velocity);
  if (sweep.mass_flows_size() > 0) run.set_mass_flow(point.mass_flow);
  if (point.mixture_index >= 0 && point.mixture_index < sweep.mixtures_size()) {
    *run.mutable_feed() = sweep.mixtures(point.mixture_index).feed();
  }
  *child.mutable_sorting_run() = std::move(run);
  if (sweep.models_size() > 0) child.mutable_sorting()->set_model(point.model);
  if (sweep.valve_modes_size() > 0) child.mutable_sorting()->set_valve_mode(point.valve_mode);
  child.set_seed(point.seed);
  return child;
}

std::string SortingModelRowName(v1::SortingModel model) {
  if (model == v1::SORTING_MODEL_UNSPECIFIED) model = v1::SORTING_MODEL_TRACKING;
  const std::string name = v1::SortingModel_Name(model);
  const std::string prefix = "SORTING_MODEL_";
  return Lower(name.rfind(prefix, 0) == 0 ? name.substr(prefix.size()) : name);
}

std::string ValveModeRowName(v1::ValveMode mode) {
  if (mode == v1::VALVE_MODE_UNSPECIFIED) mode = v1::VALVE_MODE_INSTANTANEOUS;
  const std::string name = v1::ValveMode_Name(mode);
  const std::string prefix = "VALVE_MODE_";
  return Lower(name.rfind(prefix, 0) == 0 ? name.substr(prefix.size()) : name);
}

std::string DescribeSweepPoint(const SweepPoint& point) {
  std::string s = "v=" + Shortest(point.belt_velocity) + " m/s, " + Shortest(point.mass_flow) + " kg/s, ";
  if (!point.mixture.empty()) s += point.mixture + ", ";
  return s + SortingModelRowName(point.model) + ", " + ValveModeRowName(point.valve_mode);
}

}  // namespace sorter::scenario

#include "engine/sorting/run/flight_recheck.h"

#include <chrono>
#include <cmath>
#include <limits>

#include "engine/core/format.h"
#include "engine/dem/world/dem_world.h"
#include "engine/sorting/rates/wilson_interval.h"
#include "engine/sorting/run/jet_drag_forcing.h"
#include "engine/sorting/run/sorting_setup.h"
#include "engine/sorting/valves/valve_bank.h"

namespace sorter::engine::sorting {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Commands issued this long before the start still shape the windows the particle meets
// (a lagged valve's ramps and gaps reach back at most open + close lag, <= 0.2 s).
constexpr double kReplayLookback = 0.2;  // s
// Free flights from the edge into a container take ~0.1-0.3 s; a second is generous.
constexpr double kMaxFlightTime = 1.0;   // s

struct FlightOutcome {
  Fate fate = Fate::kInFlight;
  Eigen::Vector3d crossing = Eigen::Vector3d::Constant(kNaN);  // centre where the fate was decided
};

// One particle alone through the jets into the containers; world time 0 is start.time.
EngineError FlyAlone(const FlightScene& scene, const dem::DemModel& model, const FlightStart& start,
                     FlightOutcome* out) {
  const SortingRunConfig& c = *scene.config;
  dem::DemWorld world(model, 1);
  ValveBank valves;
  if (EngineError e = ValveBank::Build(ValveBankConfigOf(c), &valves); !e.ok()) return e;
  for (const ValveCommand& v : *scene.log) {
    if (v.issued_at < start.time - kReplayLookback || v.issued_at > start.time + kMaxFlightTime) continue;
    // The log's commands were accepted in this order, so replaying them cannot be refused.
    (void)valves.Command(v.nozzle, v.particle, v.requested_start - start.time, v.requested_end - start.time,
                         v.issued_at - start.time);
  }
  JetDragForcing drag(*scene.shapes, fluid::AirProperties{c.air_density, c.air_viscosity}, c.drag_area);
  if (scene.bar != nullptr) {
    drag.SetBar(scene.bar);
    drag.SetValves(&valves, c.valves.permanently_open);
    world.AddForcing(&drag);
  }
  if (EngineError e = world.AddClump(start.shape, start.position, start.velocity, start.orientation, start.body_rate);
      !e.ok()) {
    e.message = Format("error budget: particle %u at t = %.4f s: ", start.id, start.time) + e.message;
    return e;
  }
  Eigen::Vector3d previous = start.position;
  const long long steps = std::llround(kMaxFlightTime / model.config().time_step);
  for (long long k = 0; k < steps; ++k) {
    if (EngineError e = world.Step(); !e.ok()) return e;
    if (!world.removed().empty()) {
      *out = {Fate::kLost, world.removed().front().position};
      return EngineError::Ok();
    }
    const Eigen::Vector3d& p = world.state().position[0];
    if (Fate fate; FateOfCapture(scene.capture->Classify(previous, p), &fate)) {
      *out = {fate, p};
      return EngineError::Ok();
    }
    previous = p;
  }
  *out = FlightOutcome{};
  return EngineError::Ok();
}

}  // namespace

EngineError RecheckFlights(const FlightScene& scene, const dem::DemModel& full_step,
                           const std::vector<FlightStart>& sample, SortingErrorBudget* out) {
  const auto t0 = std::chrono::steady_clock::now();
  *out = SortingErrorBudget{};
  out->fate_change_share = out->fate_change_lo = out->fate_change_hi = kNaN;
  out->mean_crossing_shift = out->max_crossing_shift = kNaN;
  if (sample.empty()) return EngineError::Ok();
  SortingRunConfig half = *scene.config;
  half.dem.time_step *= 0.5;
  dem::DemModel half_step;
  if (EngineError e = BuildSortingModel(half, *scene.shapes, &half_step); !e.ok()) return e;
  double shift_sum = 0.0, shift_max = 0.0;
  int shifts = 0;
  for (const FlightStart& s : sample) {
    FlightOutcome a, b;
    if (EngineError e = FlyAlone(scene, full_step, s, &a); !e.ok()) return e;
    if (EngineError e = FlyAlone(scene, half_step, s, &b); !e.ok()) return e;
    ++out->sampled;
    if (a.fate != b.fate) {
      ++out->fate_changes;
    } else if (a.fate != Fate::kInFlight) {
      const double d = (a.crossing - b.crossing).norm();
      shift_sum += d;
      shift_max = std::max(shift_max, d);
      ++shifts;
    }
    if (a.fate != s.run_fate) ++out->interaction_changes;
  }
  out->fate_change_share = static_cast<double>(out->fate_changes) / out->sampled;
  const ProportionInterval ci = WilsonInterval(out->fate_changes, out->sampled);
  out->fate_change_lo = ci.lower;
  out->fate_change_hi = ci.upper;
  if (shifts > 0) {
    out->mean_crossing_shift = shift_sum / shifts;
    out->max_crossing_shift = shift_max;
  }
  out->wall_time_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return EngineError::Ok();
}

}  // namespace sorter::engine::sorting

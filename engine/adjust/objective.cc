#include "engine/adjust/objective.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sorter::engine {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kClearanceSamples = 32;

Parabola Undeflected(const AdjustmentModel& model) {
  return {Eigen::Vector2d(0.0, model.start_height), Eigen::Vector2d(model.particle_velocity, 0.0),
          model.physics.gravity};
}

// First t > 0 at which the parabola crosses the jet axis in front of the outlet.
bool AxisCrossing(const Parabola& path, const JetSlice2D& jet, double* s_out) {
  const JetPose& pose = jet.pose();
  // n(t) = (p0 - O + v0 t - g/2 t^2 z) . N
  const double c0 = (path.p0 - pose.outlet).dot(pose.normal);
  const double c1 = path.v0.dot(pose.normal);
  const double c2 = -0.5 * path.g * pose.normal.y();
  double roots[2];
  int count = 0;
  if (std::abs(c2) < 1e-300) {
    if (c1 != 0.0) roots[count++] = -c0 / c1;
  } else {
    const double disc = c1 * c1 - 4.0 * c2 * c0;
    if (disc >= 0.0) {
      const double sq = std::sqrt(disc);
      roots[count++] = (-c1 - sq) / (2.0 * c2);
      roots[count++] = (-c1 + sq) / (2.0 * c2);
    }
  }
  double best_t = kInf;
  for (int i = 0; i < count; ++i) {
    if (roots[i] <= 0.0 || roots[i] >= best_t) continue;
    double s, n;
    jet.Local(path.At(roots[i]), &s, &n);
    if (s > 0.0) best_t = roots[i];
  }
  if (!std::isfinite(best_t)) return false;
  double n;
  jet.Local(path.At(best_t), s_out, &n);
  return true;
}

double ShortfallBelow(double clearance, double distance) { return std::max(0.0, clearance - distance); }

// Score of one O.2 path: zero inside the window, growing outside it.
double WindowMiss(const AdjustmentModel& model, const PlacedSorter& placed, const FlightResult& f) {
  if (!f.crossed_opening_line) return model.penalties.miss * 2.0;
  const double lo = model.opening_margin, hi = placed.opening.length - model.opening_margin;
  const double u = f.opening_coordinate;
  if (u >= lo && u <= hi) return 0.0;
  const double outside = u < lo ? lo - u : u - hi;
  return model.penalties.miss + model.penalties.miss_per_metre * outside;
}

}  // namespace

PlacedSorter PlaceSorter(const AdjustmentModel& model, const GeometryDelta& delta) {
  NozzlePlacement nozzle = model.nozzle;
  nozzle.x += delta.d_x_n;
  nozzle.jet_angle_deg += delta.d_beta_deg;
  RejectContainerPlacement reject = model.reject;
  reject.x += delta.d_x_c;
  reject.opening_angle_deg += delta.d_alpha_deg;

  PlacedSorter placed{nozzle, reject,
                      JetSlice2D(model.jet, JetPose::FromAngle(nozzle.x, nozzle.z, nozzle.jet_angle_deg), model.field),
                      RejectOpening(reject)};
  const Parabola path = Undeflected(model);
  const double t_accept = path.TimeAtHeight(model.accept.z, 0.0);
  placed.accept_x = path.At(t_accept).x();

  placed.edge_time = FirstEntryIntoJet(path, placed.jet, 0.0, t_accept);
  placed.reaches_jet = std::isfinite(placed.edge_time);
  if (placed.reaches_jet) placed.edge_x = path.At(placed.edge_time).x();
  placed.crosses_axis = AxisCrossing(path, placed.jet, &placed.axis_distance);

  // Constraints.
  const Quad reject_quad = RejectContainerQuad(reject);
  double nearest = kInf;
  for (int i = 0; i <= kClearanceSamples; ++i) {
    const double t = t_accept * i / kClearanceSamples;
    nearest = std::min(nearest, SignedDistanceToQuad(path.At(t), reject_quad));
  }
  placed.violation += ShortfallBelow(model.clearance, nearest);
  const Quad accept_quad = AcceptContainerQuad(model.accept, placed.accept_x);
  placed.violation += ShortfallBelow(model.clearance, QuadGap(reject_quad, accept_quad));
  double above_outlet = 0.0;
  if (nozzle.x <= 0.0) {
    above_outlet = -nozzle.z;  // under the belt: the belt surface is at z = 0
  } else {
    const double t_over = nozzle.x / model.particle_velocity;
    above_outlet = path.At(t_over).y() - nozzle.z;
  }
  placed.violation += ShortfallBelow(model.clearance, above_outlet);
  return placed;
}

std::vector<FlightResult> FlyAll(const AdjustmentModel& model, const PlacedSorter& placed, const Timing* timing,
                                 std::vector<std::vector<Eigen::Vector2d>>* paths) {
  FlightSetup setup;
  setup.jet = &placed.jet;
  setup.opening = placed.opening;
  setup.start_position = {0.0, model.start_height};
  setup.start_velocity = {model.particle_velocity, 0.0};
  if (timing) {
    setup.jet_open_time = placed.edge_time + timing->offset;
    setup.jet_close_time = setup.jet_open_time + timing->duration;
  }
  std::vector<FlightResult> flights;
  flights.reserve(model.particles.size());
  if (paths) paths->assign(model.particles.size(), {});
  for (size_t i = 0; i < model.particles.size(); ++i) {
    flights.push_back(Fly(model.particles[i], setup, model.physics, model.integration,
                          paths ? &(*paths)[i] : nullptr));
  }
  return flights;
}

double MeanDeflectionAngleDeg(const AdjustmentModel& model, const std::vector<FlightResult>& flights) {
  if (flights.empty()) return 0.0;
  const Parabola path = Undeflected(model);
  double sum = 0.0;
  for (const FlightResult& f : flights) {
    const Eigen::Vector2d u = path.VelocityAt(f.time);
    const double c = u.dot(f.velocity) / (u.norm() * f.velocity.norm());
    sum += std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / 3.14159265358979323846;
  }
  return sum / static_cast<double>(flights.size());
}

// The first flight that met NaN/Inf, for the error that names it.
static void NoteFailure(const std::vector<FlightResult>& flights, Evaluation* e) {
  for (size_t k = 0; k < flights.size(); ++k) {
    if (!flights[k].numerical_failure) continue;
    e->numerical_failure = true;
    e->failed_particle = static_cast<int>(k);
    e->failure_time = flights[k].time;
    return;
  }
}

Evaluation EvaluateGeometry(const AdjustmentModel& model, const PlacedSorter& placed) {
  Evaluation e;
  const double n = static_cast<double>(model.particles.size());
  if (placed.violation > 0.0) {
    e.penalty += model.penalties.infeasible + model.penalties.infeasible_per_metre * placed.violation;
  }
  if (!placed.reaches_jet || !placed.crosses_axis) {
    // Without a jet crossing nothing else is meaningful; keep the gradient toward one.
    e.penalty += model.penalties.infeasible;
    e.objective = e.penalty;
    return e;
  }
  e.term_distance = std::abs(placed.axis_distance - model.target_outlet_distance);
  double sum_crossing = 0.0, sum_angle = 0.0, score = n * model.weights.distance * e.term_distance;
  int crossing_line = 0;
  const std::vector<FlightResult> flights = FlyAll(model, placed, nullptr);
  NoteFailure(flights, &e);
  for (const FlightResult& f : flights) {
    e.steps += f.steps;
    if (!f.crossed_opening_line) {
      e.penalty += model.penalties.miss;
      continue;
    }
    ++crossing_line;
    const double off_centre = std::abs(f.opening_coordinate - 0.5 * placed.opening.length);
    const double off_square = std::abs(f.crossing_angle_deg - 90.0);
    sum_crossing += off_centre;
    sum_angle += off_square;
    score += model.weights.crossing * off_centre + model.weights.angle * off_square;
    if (f.opening_coordinate >= 0.0 && f.opening_coordinate <= placed.opening.length) ++e.crossed;
    if (f.opening_coordinate >= model.opening_margin &&
        f.opening_coordinate <= placed.opening.length - model.opening_margin)
      ++e.in_window;
  }
  if (crossing_line > 0) {
    e.term_crossing = sum_crossing / crossing_line;
    e.term_angle = sum_angle / crossing_line;
  }
  e.objective = score + e.penalty;
  return e;
}

Evaluation EvaluateTiming(const AdjustmentModel& model, const PlacedSorter& placed, const Timing& timing) {
  Evaluation e;
  const double n = static_cast<double>(model.particles.size());
  e.term_duration = timing.duration;
  if (!placed.reaches_jet) {
    e.penalty = model.penalties.infeasible;
    e.objective = e.penalty;
    return e;
  }
  double sum_crossing = 0.0, sum_angle = 0.0;
  int crossing_line = 0;
  const std::vector<FlightResult> flights = FlyAll(model, placed, &timing);
  NoteFailure(flights, &e);
  for (const FlightResult& f : flights) {
    e.steps += f.steps;
    e.penalty += WindowMiss(model, placed, f);
    if (!f.crossed_opening_line) continue;
    ++crossing_line;
    sum_crossing += std::abs(f.opening_coordinate - 0.5 * placed.opening.length);
    sum_angle += std::abs(f.crossing_angle_deg - 90.0);
    if (f.opening_coordinate >= 0.0 && f.opening_coordinate <= placed.opening.length) ++e.crossed;
    if (f.opening_coordinate >= model.opening_margin &&
        f.opening_coordinate <= placed.opening.length - model.opening_margin)
      ++e.in_window;
  }
  if (crossing_line > 0) {
    e.term_crossing = sum_crossing / crossing_line;
    e.term_angle = sum_angle / crossing_line;
  }
  e.objective = n * model.weights.duration * timing.duration + e.penalty;
  return e;
}

}  // namespace sorter::engine

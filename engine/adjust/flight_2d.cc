#include "engine/adjust/flight_2d.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sorter::engine {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEventTimeTolerance = 1e-12;  // s, event location stops below this...
constexpr double kEventDistanceTolerance = 1e-13;  // m, ...or this close to the boundary
constexpr double kMinProbeStep = 5e-6;          // s, smallest march step toward the jet
                                                // (0.2 mm at 40 m/s; the region is >= 4 mm wide)
constexpr int kMaxSegments = 64;                // a flight has a handful; guards loops

enum EventBits : int { kLeftJet = 1, kCrossedLine = 2, kHitFloor = 4, kNonFinite = 8 };

// Right-hand side dy/dt of the flight ODE with the valve state fixed for the step.
struct FlightRhs {
  const JetSlice2D* jet;
  bool jet_open;
  bool drag_everywhere;
  double drag_per_mass;  // 1/2 rho c_D A / m, 1/m
  double gravity;

  State4 operator()(const State4& y) const {
    const Eigen::Vector2d p(y[0], y[1]);
    const Eigen::Vector2d v(y[2], y[3]);
    Eigen::Vector2d a(0.0, -gravity);
    bool in_jet = false;
    Eigen::Vector2d u = Eigen::Vector2d::Zero();
    if (jet_open) in_jet = jet->MarginAndVelocity(p, &u) > 0.0;
    if (in_jet || drag_everywhere) {
      const Eigen::Vector2d w = u - v;
      a += drag_per_mass * w.norm() * w;
    }
    return State4(y[2], y[3], a.x(), a.y());
  }
};

double FrontDistance(const OpeningLine& o, const Eigen::Vector2d& p) { return -o.inward.dot(p - o.p0); }

double CrossingAngleDeg(const OpeningLine& o, const Eigen::Vector2d& v) {
  const double speed = v.norm();
  if (speed <= 0.0) return 0.0;
  return std::acos(std::clamp(v.dot(o.along) / speed, -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

// Smallest tau > 0 at which c0 + c1 tau + c2 tau^2 falls through zero, or +inf.
double FirstFallingRoot(double c0, double c1, double c2) {
  double roots[2];
  int count = 0;
  if (std::abs(c2) < 1e-300) {
    if (c1 != 0.0) roots[count++] = -c0 / c1;
  } else {
    const double disc = c1 * c1 - 4.0 * c2 * c0;
    if (disc >= 0.0) {
      const double sq = std::sqrt(disc);
      // Numerically stable pair of roots.
      const double q = -0.5 * (c1 + std::copysign(sq, c1));
      if (q != 0.0) roots[count++] = q / c2;
      if (q != 0.0) roots[count++] = c0 / q;
      else roots[count++] = 0.0;
    }
  }
  double best = kInf;
  for (int i = 0; i < count; ++i) {
    const double tau = roots[i];
    if (tau > 1e-15 && tau < best && c1 + 2.0 * c2 * tau < 0.0) best = tau;
  }
  return best;
}

}  // namespace

double Parabola::TimeAtHeight(double z, double t_from) const {
  // p0.z + v0.z t - g/2 t^2 = z, falling branch.
  const double a = 0.5 * g, b = -v0.y(), c = z - p0.y();
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return kInf;
  const double t = (-b + std::sqrt(disc)) / (2.0 * a);
  return t >= t_from ? t : kInf;
}

double FirstEntryIntoJet(const Parabola& path, const JetSlice2D& jet, double t_from, double t_to) {
  Eigen::Vector2d lo, hi;
  jet.Bounds(&lo, &hi);
  double a = t_from, b = t_to;
  const double vx = path.v0.x();
  if (vx > 0.0) {
    a = std::max(a, (lo.x() - path.p0.x()) / vx);
    b = std::min(b, (hi.x() - path.p0.x()) / vx);
  } else if (vx < 0.0) {
    a = std::max(a, (hi.x() - path.p0.x()) / vx);
    b = std::min(b, (lo.x() - path.p0.x()) / vx);
  } else if (path.p0.x() < lo.x() || path.p0.x() > hi.x()) {
    return kInf;
  }
  if (!(a <= b)) return kInf;
  // March along the parabola in steps that cannot jump over the region: the region's
  // margin is Lipschitz in position with constant sqrt(1 + (k S)^2) < 1.1, so a step of
  // |margin| / (1.25 speed) stays outside. Far from the jet the steps grow quickly.
  double outside = a;
  double t = a;
  for (int guard = 0; guard < 100000; ++guard) {
    const Eigen::Vector2d p = path.At(t);
    const double margin = jet.RegionMargin(p);
    if (margin > 0.0) {
      if (t == a) return a;
      double in = t;
      while (in - outside > kEventTimeTolerance) {
        const double mid = 0.5 * (in + outside);
        (jet.Inside(path.At(mid)) ? in : outside) = mid;
      }
      return in;
    }
    if (t >= b) return kInf;
    outside = t;
    const double speed = path.VelocityAt(t).norm() + path.g * 1e-2 + 1e-6;
    t = std::min(b, t + std::max(-margin / (1.25 * speed), kMinProbeStep));
  }
  return kInf;
}

FlightResult Fly(const Particle2D& particle, const FlightSetup& setup, const FlightPhysics& physics,
                 const IntegrationSettings& integration, std::vector<Eigen::Vector2d>* path) {
  FlightResult result;
  // A step that is not positive would never advance (the adaptive one would stay at 0):
  // report it as a numerical failure instead of hanging.
  if (!(integration.time_step > 0.0) || !std::isfinite(integration.time_step)) {
    result.numerical_failure = true;
    return result;
  }
  const OpeningLine& opening = setup.opening;
  const JetSlice2D& jet = *setup.jet;
  const bool drag_everywhere = physics.air_drag_in_free_flight;
  const double drag_per_mass =
      0.5 * physics.air_density * physics.drag_coefficient * particle.area / particle.mass;

  double t = 0.0;
  State4 y(setup.start_position.x(), setup.start_position.y(), setup.start_velocity.x(),
           setup.start_velocity.y());
  bool coupled = drag_everywhere;
  double adaptive_h = integration.time_step;
  if (path) path->push_back(setup.start_position);

  auto finish_crossing = [&](double at, const Eigen::Vector2d& p, const Eigen::Vector2d& v) {
    result.crossed_opening_line = true;
    result.time = at;
    result.position = p;
    result.velocity = v;
    result.opening_coordinate = (p - opening.p0).dot(opening.along);
    result.crossing_angle_deg = CrossingAngleDeg(opening, v);
    if (path) path->push_back(p);
  };
  auto finish_other = [&](double at, const State4& s) {
    result.time = at;
    result.position = {s[0], s[1]};
    result.velocity = {s[2], s[3]};
    if (path) path->push_back(result.position);
  };

  for (int segment = 0; segment < kMaxSegments; ++segment) {
    if (t >= physics.max_flight_time) break;
    if (!coupled) {
      const Parabola arc{{y[0], y[1]}, {y[2], y[3]}, physics.gravity};
      const double tau_floor = arc.TimeAtHeight(physics.floor_z, 0.0);
      const double c0 = FrontDistance(opening, arc.p0);
      const double c1 = -opening.inward.dot(arc.v0);
      const double c2 = 0.5 * physics.gravity * opening.inward.y();
      const double tau_line = FirstFallingRoot(c0, c1, c2);
      const double tau_end = std::min({tau_floor, tau_line, physics.max_flight_time - t});
      double tau_enter = kInf;
      const double open_from = std::max(0.0, setup.jet_open_time - t);
      const double open_to = std::min(tau_end, setup.jet_close_time - t);
      if (open_from < open_to) tau_enter = FirstEntryIntoJet(arc, jet, open_from, open_to);
      if (path) {
        const double tau_stop = std::min(tau_enter, tau_end);
        for (double tau = 1e-3; tau < tau_stop; tau += 1e-3) path->push_back(arc.At(tau));
      }
      if (tau_enter < tau_end) {
        const Eigen::Vector2d p = arc.At(tau_enter), v = arc.VelocityAt(tau_enter);
        y = State4(p.x(), p.y(), v.x(), v.y());
        t += tau_enter;
        coupled = true;
        continue;
      }
      if (tau_line <= tau_end) {
        finish_crossing(t + tau_line, arc.At(tau_line), arc.VelocityAt(tau_line));
      } else {
        const Eigen::Vector2d p = arc.At(tau_end), v = arc.VelocityAt(tau_end);
        finish_other(t + tau_end, State4(p.x(), p.y(), v.x(), v.y()));
      }
      return result;
    }

    // Coupled segment: the valve state is constant until `limit`.
    const bool jet_open = t >= setup.jet_open_time && t < setup.jet_close_time;
    if (!jet_open && !drag_everywhere) {
      coupled = false;  // entered exactly as the valve closed
      continue;
    }
    double limit = physics.max_flight_time;
    if (jet_open) limit = std::min(limit, setup.jet_close_time);
    else if (t < setup.jet_open_time) limit = std::min(limit, setup.jet_open_time);
    if (jet_open) result.deflected = true;
    const FlightRhs rhs{&jet, jet_open, drag_everywhere, drag_per_mass, physics.gravity};

    auto step = [&](const State4& from, double h) -> State4 {
      ++result.steps;
      switch (integration.integrator) {
        case Integrator::kForwardEuler: return StepForwardEuler(rhs, from, h);
        case Integrator::kHeun: return StepHeun(rhs, from, h);
        case Integrator::kRungeKutta4: return StepRungeKutta4(rhs, from, h);
        case Integrator::kDormandPrince45: return StepDormandPrince45(rhs, from, h, nullptr);
      }
      return from;
    };
    auto events = [&](const State4& from, const State4& to) -> int {
      int bits = 0;
      if (!to.allFinite()) return kNonFinite;
      const Eigen::Vector2d p_to(to[0], to[1]);
      if (!drag_everywhere && !jet.Inside(p_to)) bits |= kLeftJet;
      if (FrontDistance(opening, {from[0], from[1]}) > 0.0 && FrontDistance(opening, p_to) <= 0.0)
        bits |= kCrossedLine;
      if (to[1] < physics.floor_z) bits |= kHitFloor;
      return bits;
    };

    bool segment_done = false;
    while (!segment_done) {
      double h = std::min(integration.time_step, limit - t);
      State4 next;
      if (integration.integrator == Integrator::kDormandPrince45) {
        for (;;) {
          h = std::min(adaptive_h, limit - t);
          State4 err;
          ++result.steps;
          next = StepDormandPrince45(rhs, y, h, &err);
          double norm = 0.0;
          for (int i = 0; i < 4; ++i) {
            const double scale = integration.absolute_tolerance +
                                 integration.relative_tolerance * std::max(std::abs(y[i]), std::abs(next[i]));
            norm = std::max(norm, std::abs(err[i]) / scale);
          }
          if (!std::isfinite(norm)) {
            result.numerical_failure = true;
            finish_other(t, y);
            return result;
          }
          const double factor = norm > 0.0 ? 0.9 * std::pow(norm, -0.2) : 5.0;
          if (norm <= 1.0) {
            // A step clipped by `limit` says nothing about the natural step size.
            if (h == adaptive_h) adaptive_h = h * std::clamp(factor, 0.2, 5.0);
            break;
          }
          adaptive_h = h * std::clamp(factor, 0.1, 0.9);
          if (adaptive_h < 1e-14) {
            result.numerical_failure = true;
            finish_other(t, y);
            return result;
          }
        }
      } else {
        next = step(y, h);
      }

      int bits = events(y, next);
      if (bits == 0) {
        t += h;
        y = next;
        if (path) path->push_back({y[0], y[1]});
        if (t >= limit) {
          segment_done = true;
          if (!drag_everywhere) coupled = false;
        }
        continue;
      }
      if (bits & kNonFinite) {
        result.numerical_failure = true;
        finish_other(t, y);
        return result;
      }
      // Locate the first event inside the step. Each event has a continuous indicator that
      // is positive before it and <= 0 after; its root in h is found by the Illinois
      // variant of regula falsi (superlinear, robust), and the earliest root wins.
      double loud = h;
      State4 loud_state = next;
      if (!(bits & kNonFinite)) {
        const int triggered = bits;
        for (int bit : {kLeftJet, kCrossedLine, kHitFloor}) {
          if (!(triggered & bit)) continue;
          auto indicator = [&](const State4& s) -> double {
            const Eigen::Vector2d p(s[0], s[1]);
            if (bit == kLeftJet) return jet.RegionMargin(p);
            if (bit == kCrossedLine) return FrontDistance(opening, p);
            return s[1] - physics.floor_z;
          };
          double a = 0.0, fa = indicator(y);
          double b = loud, fb = indicator(bit == kLeftJet || loud != h ? step(y, loud) : next);
          if (!(fa > 0.0) || fb > 0.0) continue;  // not bracketed within the earlier root
          State4 sb = step(y, b);
          int side = 0;
          for (int it = 0; it < 60 && b - a > kEventTimeTolerance; ++it) {
            double c = (a * fb - b * fa) / (fb - fa);
            if (!(c > a && c < b)) c = 0.5 * (a + b);
            const State4 sc = step(y, c);
            const double fc = indicator(sc);
            if (std::abs(fc) <= kEventDistanceTolerance) {  // on the boundary: done
              b = c;
              sb = sc;
              break;
            }
            if (fc > 0.0) {
              a = c;
              fa = fc;
              if (side == -1) fb *= 0.5;
              side = -1;
            } else {
              b = c;
              fb = fc;
              sb = sc;
              if (side == 1) fa *= 0.5;
              side = 1;
            }
          }
          if (b < loud || (b == loud && loud_state == next)) {
            loud = b;
            loud_state = sb;
          }
        }
        bits = events(y, loud_state);
        if (bits == 0) bits = triggered;  // the root sits on the boundary itself
      }
      t += loud;
      y = loud_state;
      if (bits & kNonFinite) {
        result.numerical_failure = true;
        finish_other(t, y);
        return result;
      }
      if (bits & kCrossedLine) {
        finish_crossing(t, {y[0], y[1]}, {y[2], y[3]});
        return result;
      }
      if (bits & kHitFloor) {
        finish_other(t, y);
        return result;
      }
      // Left the jet: continue on the exact parabola.
      if (path) path->push_back({y[0], y[1]});
      coupled = false;
      segment_done = true;
    }
  }
  finish_other(t, y);
  return result;
}

}  // namespace sorter::engine

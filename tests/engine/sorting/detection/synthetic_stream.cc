#include "synthetic_stream.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <map>

namespace sorter::engine::sorting::synthetic {

Crossing CrossingOf(const SyntheticParticle& p, double x, double frame_period) {
  for (size_t n = 0; n + 1 < p.position.size(); ++n) {
    if (p.position[n].x() < x && p.position[n + 1].x() >= x) {
      const Eigen::Vector2d v = p.velocity[n];
      const double dt = (x - p.position[n].x()) / v.x();
      Crossing c;
      c.time = (p.first_frame + static_cast<double>(n)) * frame_period + dt;
      c.y = p.position[n].y() + v.y() * dt;
      c.velocity = v;
      return c;
    }
  }
  assert(false && "path does not cross x");
  return {};
}

SyntheticParticle MakeParticle(uint32_t id, int first_frame, const Eigen::Vector2d& start, const Eigen::Vector2d& v0,
                               double step_sigma, double frame_period, double x_end, std::mt19937_64* rng) {
  SyntheticParticle p;
  p.id = id;
  p.first_frame = first_frame;
  p.position.push_back(start);
  Eigen::Vector2d v = v0;
  while (p.position.back().x() <= x_end) {
    p.velocity.push_back(v);
    p.position.push_back(p.position.back() + v * frame_period);
    if (step_sigma > 0.0 && p.position.back().x() < 0.0) {
      v.x() += step_sigma * StandardNormal(rng);
      v.y() += step_sigma * StandardNormal(rng);
    }
  }
  return p;
}

std::vector<SyntheticParticle> MakeStream(const StreamSpec& spec, const TrackerConfig& tracker, double x_end) {
  std::mt19937_64 rng(spec.seed);
  const double period = 1.0 / tracker.frame_rate;
  const double area_start = tracker.x_detect - tracker.camera_length;
  std::vector<SyntheticParticle> stream;
  for (int frame = 0; static_cast<int>(stream.size()) < spec.particles; ++frame) {
    if (UnitUniform(&rng) >= spec.spawn_probability) continue;
    double y = 0.0;
    bool clear = false;
    for (int attempt = 0; attempt < 20 && !clear; ++attempt) {
      y = 0.01 + 0.12 * UnitUniform(&rng);
      clear = std::none_of(stream.begin(), stream.end(), [&](const SyntheticParticle& q) {
        return frame - q.first_frame < 10 && std::abs(q.position[0].y() - y) < spec.min_spawn_gap_y;
      });
    }
    if (!clear) continue;
    // Start within one frame's travel upstream of the area, so the entry phase is random.
    const Eigen::Vector2d v0(spec.vx_mean + spec.vx_sigma * StandardNormal(&rng), spec.vy_sigma * StandardNormal(&rng));
    const Eigen::Vector2d start(area_start - 0.001 - v0.x() * period * UnitUniform(&rng), y);
    SyntheticParticle p = MakeParticle(static_cast<uint32_t>(stream.size() + 1), frame, start, v0, spec.step_sigma,
                                       period, x_end, &rng);
    p.reject = (stream.size() % 2) == 0;
    p.y_extent = 0.004 + 0.008 * UnitUniform(&rng);
    stream.push_back(std::move(p));
  }
  return stream;
}

std::vector<ArrivalPrediction> RunTracker(const std::vector<SyntheticParticle>& stream, const DetectionNoise& noise,
                                          Tracker* tracker) {
  const TrackerConfig& c = tracker->config();
  const double period = 1.0 / c.frame_rate;
  std::mt19937_64 rng(noise.seed);
  int last_frame = 0;
  for (const SyntheticParticle& p : stream) {
    last_frame = std::max(last_frame, p.first_frame + static_cast<int>(p.position.size()));
  }
  std::vector<ArrivalPrediction> out;
  std::vector<Measurement> in_area;
  for (int frame = 0; frame <= last_frame + c.max_missed + 2; ++frame) {
    in_area.clear();
    for (const SyntheticParticle& p : stream) {
      const int n = frame - p.first_frame;
      if (n < 0 || n >= static_cast<int>(p.position.size())) continue;
      const Eigen::Vector2d& x = p.position[n];
      if (x.x() < c.x_detect - c.camera_length || x.x() > c.x_detect) continue;
      Measurement m{p.id, x.x(), x.y(), p.y_extent, p.reject};
      ApplyNoise(noise, &m, &rng);
      in_area.push_back(m);
    }
    tracker->Frame(frame * period, in_area, &out);
  }
  return out;
}

ArrivalErrors ScoreArrivals(const std::vector<SyntheticParticle>& stream, const std::vector<ArrivalPrediction>& predictions,
                            double x_activation, double frame_period) {
  std::map<uint32_t, const SyntheticParticle*> by_id;
  for (const SyntheticParticle& p : stream) by_id[p.id] = &p;
  std::map<uint32_t, bool> seen;
  ArrivalErrors e;
  double sum_t = 0.0, sum_y = 0.0;
  for (const ArrivalPrediction& a : predictions) {
    if (seen[a.particle]) {
      ++e.duplicates;
      continue;
    }
    seen[a.particle] = true;
    const Crossing truth = CrossingOf(*by_id.at(a.particle), x_activation, frame_period);
    sum_t += (a.arrival_time - truth.time) * (a.arrival_time - truth.time);
    sum_y += (a.y_at_arrival - truth.y) * (a.y_at_arrival - truth.y);
    ++e.scored;
  }
  if (e.scored > 0) {
    e.rms_time = std::sqrt(sum_t / e.scored);
    e.rms_y = std::sqrt(sum_y / e.scored);
  }
  return e;
}

}  // namespace sorter::engine::sorting::synthetic

#include "engine/adjust/adjustment_table.h"

#include <algorithm>

namespace sorter::engine {
namespace {

double Lerp(double a, double b, double w) { return a + w * (b - a); }

AdjustmentRow Blend(const AdjustmentRow& a, const AdjustmentRow& b, double w) {
  AdjustmentRow r = w < 0.5 ? a : b;  // counts and bookkeeping from the nearer row
  r.belt_velocity = Lerp(a.belt_velocity, b.belt_velocity, w);
  r.particle_velocity = Lerp(a.particle_velocity, b.particle_velocity, w);
  r.d_alpha_deg = Lerp(a.d_alpha_deg, b.d_alpha_deg, w);
  r.d_beta_deg = Lerp(a.d_beta_deg, b.d_beta_deg, w);
  r.d_x_c = Lerp(a.d_x_c, b.d_x_c, w);
  r.d_x_n = Lerp(a.d_x_n, b.d_x_n, w);
  r.alpha_deg = Lerp(a.alpha_deg, b.alpha_deg, w);
  r.beta_deg = Lerp(a.beta_deg, b.beta_deg, w);
  r.x_c = Lerp(a.x_c, b.x_c, w);
  r.x_n = Lerp(a.x_n, b.x_n, w);
  r.activation_duration = Lerp(a.activation_duration, b.activation_duration, w);
  r.activation_offset = Lerp(a.activation_offset, b.activation_offset, w);
  r.edge_x = Lerp(a.edge_x, b.edge_x, w);
  r.activation_x = Lerp(a.activation_x, b.activation_x, w);
  r.accept_x = Lerp(a.accept_x, b.accept_x, w);
  r.objective_geometry = Lerp(a.objective_geometry, b.objective_geometry, w);
  r.objective_timing = Lerp(a.objective_timing, b.objective_timing, w);
  r.term_distance = Lerp(a.term_distance, b.term_distance, w);
  r.term_crossing = Lerp(a.term_crossing, b.term_crossing, w);
  r.term_angle = Lerp(a.term_angle, b.term_angle, w);
  r.deflection_angle_deg = Lerp(a.deflection_angle_deg, b.deflection_angle_deg, w);
  return r;
}

}  // namespace

AdjustmentRow InterpolateAdjustment(const std::vector<AdjustmentRow>& all, const std::string& material, double v,
                                    bool* clamped) {
  std::vector<const AdjustmentRow*> rows;
  for (const auto& r : all) {
    if (r.material == material) rows.push_back(&r);
  }
  if (clamped) *clamped = false;
  if (rows.empty()) return AdjustmentRow{};
  std::sort(rows.begin(), rows.end(),
            [](const AdjustmentRow* a, const AdjustmentRow* b) { return a->particle_velocity < b->particle_velocity; });
  if (v <= rows.front()->particle_velocity || v >= rows.back()->particle_velocity) {
    const bool low = v <= rows.front()->particle_velocity;
    const AdjustmentRow& end = low ? *rows.front() : *rows.back();
    if (clamped) *clamped = v != end.particle_velocity;
    return end;
  }
  for (size_t i = 1; i < rows.size(); ++i) {
    if (v <= rows[i]->particle_velocity) {
      const double span = rows[i]->particle_velocity - rows[i - 1]->particle_velocity;
      const double w = span > 0.0 ? (v - rows[i - 1]->particle_velocity) / span : 0.0;
      return Blend(*rows[i - 1], *rows[i], w);
    }
  }
  return *rows.back();
}

}  // namespace sorter::engine

// The adjustment table: per material and belt velocity, the arrangement (O.1) and timing
// (O.2) that the optimiser found, and piecewise-linear interpolation in the particle
// velocity so that a sorting run at any belt velocity is configured from it (the
// "adaptive sorter", seed §5.2 and Fig. 11 whose abscissa is the particle velocity).
#pragma once

#include <string>
#include <vector>

namespace sorter::engine {

struct AdjustmentRow {
  std::string material;
  double belt_velocity = 0.0;        // m/s
  double particle_velocity = 0.0;    // m/s, mean at the belt edge
  // O.1 geometry, as deviations from the initial arrangement and as absolute values.
  double d_alpha_deg = 0.0, d_beta_deg = 0.0, d_x_c = 0.0, d_x_n = 0.0;
  double alpha_deg = 0.0, beta_deg = 0.0, x_c = 0.0, x_n = 0.0;
  // O.2 timing.
  double activation_duration = 0.0;  // s, Delta t
  double activation_offset = 0.0;    // s, tau
  double edge_x = 0.0;               // m, x_E: undeflected path enters the jet's region
  double activation_x = 0.0;         // m, x_A = v_p tau + x_E (use this in 3D, not tau)
  double accept_x = 0.0;             // m, accept opening centre
  double objective_geometry = 0.0, objective_timing = 0.0;
  double term_distance = 0.0;        // m, |I - 3 cm|
  double term_crossing = 0.0;        // m, mean |II - l_c/2| (O.1)
  double term_angle = 0.0;           // deg, mean |III - 90| (O.1)
  // deg, mean angle between the pulsed (O.2) paths at the opening and the undeflected
  // path at the same instant: how far the jet has to turn the particles.
  double deflection_angle_deg = 0.0;
  int particle_count = 0;
  int hits_geometry = 0;             // paths entering the opening, jet permanently open
  int hits_timing = 0;               // paths entering the opening window, pulsed jet
  int generations_geometry = 0, generations_timing = 0;
  long long evaluations = 0;
};

// Rows of one material interpolated at particle velocity v. Outside the table's range the
// end row is returned (no extrapolation) and *clamped is set.
AdjustmentRow InterpolateAdjustment(const std::vector<AdjustmentRow>& rows, const std::string& material, double v,
                                    bool* clamped = nullptr);

}  // namespace sorter::engine

#include "worker/sorting_result_convert.h"

#include <algorithm>

namespace sorter::worker {

namespace es = engine::sorting;

v1::SortingResult ToSortingResult(const es::SortingRunResult& r) {
  v1::SortingResult out;
  const es::SortingSummary& s = r.summary;
  v1::SortingSummaryRow* p = out.add_summary();
  p->set_belt_velocity(s.belt_velocity);
  p->set_mass_flow(s.mass_flow);
  p->set_model(s.model);
  p->set_valve_mode(s.valve_mode);
  p->set_measured_particle_velocity(s.measured_particle_velocity);
  p->set_line_scan_velocity(s.line_scan_velocity);
  p->set_arrangement_optimised(s.arrangement_optimised);
  const es::SortingArrangement& a = s.arrangement;
  p->set_nozzle_x(a.nozzle.x);
  p->set_nozzle_z(a.nozzle.z);
  p->set_jet_angle_deg(a.nozzle.jet_angle_deg);
  p->set_reject_x(a.reject.x);
  p->set_reject_z(a.reject.z);
  p->set_opening_angle_deg(a.reject.opening_angle_deg);
  p->set_accept_x(a.accept_x);
  p->set_activation_x(a.activation_x);
  p->set_activation_duration(a.activation_duration);
  p->set_inserted(s.inserted);
  p->set_activations(s.activations);
  p->set_narrowed(s.narrowed);
  p->set_blocked(s.blocked);
  p->set_merged(s.merged);
  p->set_narrowed_share(s.narrowed_share);
  p->set_tracks_started(s.tracks_started);
  p->set_tracks_dropped(s.tracks_dropped);
  p->set_simulated_time(s.simulated_time);
  p->set_stopped_at_target(s.stopped_at_target);
  p->set_steps(s.steps);
  p->set_sphere_steps(s.sphere_steps);
  p->set_wall_time_seconds(s.wall_time_seconds);
  p->set_sphere_steps_per_second(s.sphere_steps_per_second);
  p->set_feed_inlet_built(s.subsystems.feed_inlet);
  p->set_tracker_built(s.subsystems.tracker);
  p->set_jets_built(s.subsystems.jets);
  p->set_jets_built_at(s.subsystems.jets_built_at);
  p->set_fluid_seconds(s.subsystems.fluid_seconds);
  p->set_coupled_clump_steps(s.subsystems.coupled_clump_steps);
  p->set_peak_clumps(s.peak_clumps);
  p->set_peak_spheres(s.peak_spheres);
  p->set_neighbour_rebuilds(s.neighbour_rebuilds);
  p->set_dem_kernel(s.dem_kernel);
  for (const es::StageTimeRow& st : r.step_profile) {
    v1::SortingStageRow* q = out.add_step_profile();
    q->set_stage(st.stage);
    q->set_seconds(st.seconds);
    q->set_share(st.share);
    q->set_per_step_us(st.per_step_us);
  }
  for (const es::RateRow& e : r.rates) {
    v1::SortingRateRow* q = out.add_rates();
    q->set_particle_class(e.particle_class);
    q->set_with_fate(e.with_fate);
    q->set_correct(e.correct);
    q->set_wrong(e.wrong);
    q->set_lost(e.lost);
    q->set_in_flight(e.in_flight);
    q->set_rate(e.rate);
    q->set_rate_lo(e.rate_lo);
    q->set_rate_hi(e.rate_hi);
    q->set_wrong_share(e.wrong_share);
    q->set_lost_share(e.lost_share);
    q->set_mass_recovery(e.mass_recovery);
    q->set_purity(e.purity);
  }
  for (const es::RateSampleRow& e : r.rate_series) {
    v1::SortingRateSampleRow* q = out.add_rate_series();
    q->set_time(e.time);
    q->set_reject_with_fate(e.reject_with_fate);
    q->set_accept_with_fate(e.accept_with_fate);
    q->set_tnr(e.tnr);
    q->set_tnr_lo(e.tnr_lo);
    q->set_tnr_hi(e.tnr_hi);
    q->set_tpr(e.tpr);
    q->set_tpr_lo(e.tpr_lo);
    q->set_tpr_hi(e.tpr_hi);
    q->set_activations(e.activations);
  }
  for (const es::ParticleFateRow& e : r.fates) {
    v1::ParticleFateRow* q = out.add_fates();
    q->set_particle(e.particle);
    q->set_material(e.material);
    q->set_reject(e.reject);
    q->set_detected(e.detected);
    q->set_classified_reject(e.classified_reject);
    q->set_commands(e.commands);
    q->set_fate(e.fate);
    q->set_time(e.time);
    q->set_mass(e.mass);
    q->set_edge_velocity(e.edge_velocity);
  }
  out.set_nozzle_log_rows(static_cast<int64_t>(r.nozzle_log.size()));
  const es::SortingErrorBudget& b = r.error_budget;
  v1::SortingErrorBudget* q = out.mutable_error_budget();
  q->set_sampled(b.sampled);
  q->set_fate_changes(b.fate_changes);
  q->set_fate_change_share(b.fate_change_share);
  q->set_fate_change_lo(b.fate_change_lo);
  q->set_fate_change_hi(b.fate_change_hi);
  q->set_mean_crossing_shift(b.mean_crossing_shift);
  q->set_max_crossing_shift(b.max_crossing_shift);
  q->set_interaction_changes(b.interaction_changes);
  q->set_wall_time_seconds(b.wall_time_seconds);
  for (const std::string& w : r.warnings) out.add_warnings(w);
  for (const es::PredictionSummaryRow& e : r.prediction_summary) {
    v1::SortingPredictionSummaryRow* q = out.add_prediction_summary();
    q->set_model(e.model);
    q->set_predictions(e.predictions);
    q->set_with_truth(e.with_truth);
    q->set_particles(e.particles);
    q->set_mean_abs_time_error_ms(e.mean_abs_time_error_ms);
    q->set_rms_time_error_ms(e.rms_time_error_ms);
    q->set_p95_abs_time_error_ms(e.p95_abs_time_error_ms);
    q->set_mean_abs_y_error_mm(e.mean_abs_y_error_mm);
    q->set_rms_y_error_mm(e.rms_y_error_mm);
    q->set_p95_abs_y_error_mm(e.p95_abs_y_error_mm);
    q->set_y_error_over_half_pitch_share(e.y_error_over_half_pitch_share);
    q->set_camera_particles(e.camera_particles);
    q->set_tracks_started(e.tracks_started);
    q->set_tracks_per_particle_mean(e.tracks_per_particle_mean);
    q->set_tracks_per_particle_max(e.tracks_per_particle_max);
    q->set_fragmented_particles(e.fragmented_particles);
    q->set_gate_misses(e.gate_misses);
    q->set_association_errors(e.association_errors);
    q->set_never_tracked(e.never_tracked);
  }
  for (const es::PredictionRow& e : r.predictions) {
    v1::SortingPredictionRow* q = out.add_predictions();
    q->set_particle(e.particle);
    q->set_material(e.material);
    q->set_model(e.model);
    q->set_fired(e.fired);
    q->set_track_id(e.track_id);
    q->set_detect_time(e.detect_time);
    q->set_predicted_time(e.predicted_time);
    q->set_predicted_y(e.predicted_y);
    q->set_true_time(e.true_time);
    q->set_true_y(e.true_y);
    q->set_time_error(e.time_error);
    q->set_y_error(e.y_error);
  }
  return out;
}

void NozzleLogBlock(const std::vector<es::NozzleLogRow>& log, size_t first, size_t count,
                    google::protobuf::RepeatedPtrField<v1::NozzleLogRow>* out) {
  out->Clear();
  const size_t end = std::min(log.size(), first + count);
  if (first < end) out->Reserve(static_cast<int>(end - first));
  for (size_t i = first; i < end; ++i) {
    const es::NozzleLogRow& e = log[i];
    v1::NozzleLogRow* q = out->Add();
    q->set_nozzle(e.nozzle);
    q->set_particle(e.particle);
    q->set_issued_at(e.issued_at);
    q->set_requested_start(e.requested_start);
    q->set_requested_end(e.requested_end);
    q->set_effective_start(e.effective_start);
    q->set_effective_end(e.effective_end);
    q->set_narrowed(e.narrowed);
    q->set_blocked(e.blocked);
    q->set_merged(e.merged);
  }
}

}  // namespace sorter::worker

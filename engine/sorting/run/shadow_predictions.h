// Shadow predictions (issue 18): every sorting run evaluates line scan, tracking and ICV on
// the same particles, whichever model fires the valves, so that the models' prediction
// errors are compared particle by particle instead of only through the rates.
//
// The run feeds the recorder
//   - every model's ArrivalPrediction (from the same detection events the firing model
//     uses: line crossings for line scan and ICV, camera frames for tracking);
//   - the truth: when and at which y each particle's centroid really crossed x = x_A
//     (interpolated linearly inside the DEM step);
//   - for the tracker's diagnostics: the particles each camera frame saw, and the tracks
//     that ended (with the truth ids of their measurements).
// Finish pairs each prediction with its particle's crossing (NaN when it never crossed
// during the run) and summarises per model.
//
// Only what happens after the warm-up is recorded, crossings included: the arrangement, x_A
// with it, is final then (a prediction is made before its particle reaches x_A).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "engine/core/state_stream.h"
#include "engine/sorting/detection/detection_types.h"
#include "engine/sorting/detection/tracker.h"
#include "engine/sorting/run/sorting_config.h"

namespace sorter::engine::sorting {

// Per model over `rows` (those of other models are skipped): errors over the rows with a
// truth; |error| statistics in ms and mm; the 95th percentile by linear interpolation
// between order statistics (rank 0.95 (n - 1)); NaN statistics without rows with a
// truth. half_pitch: m, the |y error| above which the nozzle choice may miss a nozzle.
PredictionSummaryRow SummarisePredictions(SortingModelKind model, const std::vector<PredictionRow>& rows,
                                          double half_pitch);

class ShadowPredictions {
 public:
  // A prediction of `model`; `fired`: the run's model. Recorded only after the warm-up.
  void Record(SortingModelKind model, bool fired, const ArrivalPrediction& p, const std::string& material);
  // The particle's centroid crossed x_A at t (s) at y (m); the first crossing counts.
  void NoteArrival(uint32_t particle, double t, double y);
  // The camera saw `particle` in a frame after the warm-up.
  void NoteCameraParticle(uint32_t particle);
  // Tracks that ended (Tracker::TakeEndedTracks), after the warm-up or alive at the end.
  void NoteEndedTracks(const std::vector<EndedTrack>& tracks);

  // Rows with their truth and errors, and the three models' summaries; tracking's carries
  // the diagnostics, with gate_misses and tracks_started counted since the warm-up by the
  // caller.
  void Finish(double half_pitch, long long gate_misses, long long tracks_started, std::vector<PredictionRow>* rows,
              std::vector<PredictionSummaryRow>* summary) const;

  // Checkpoints: everything recorded so far.
  void SaveState(StateWriter* out) const;
  bool LoadState(StateReader* in);

 private:
  struct Arrival {
    double time;
    double y;
  };
  std::vector<PredictionRow> rows_;                 // truth filled in by Finish
  std::map<uint32_t, Arrival> arrivals_;            // by particle
  std::map<uint32_t, int> tracks_of_particle_;      // camera particles: tracks holding them
  long long association_errors_ = 0;
};

}  // namespace sorter::engine::sorting

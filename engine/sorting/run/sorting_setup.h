// Building a sorting run from its config: the engine's own checks (the service validates
// fields first; this is the last line of defence for direct callers), the DEM model, the
// tracker's settings, and the adaptive arrangement from the 2D adjustment model.
#pragma once

#include <vector>

#include "engine/adjust/adjustment_table.h"
#include "engine/core/engine_error.h"
#include "engine/dem/world/dem_model.h"
#include "engine/sorting/run/container_capture.h"
#include "engine/sorting/detection/tracker_config.h"
#include "engine/sorting/run/sorting_config.h"
#include "engine/sorting/run/sorting_shapes.h"

namespace sorter::engine::sorting {

// The fastest particle the checks assume at a belt velocity: 1.5 v_belt + 0.5 m/s (the
// chute's drop can push particles past the belt; Fig. 8 of the seed stays below it).
double MaxParticleVelocity(double belt_velocity);

// InvalidConfig naming the field: ranges, a nozzle bar outside the domain, a container
// that intersects the belt, a frame rate too low to see a particle twice.
EngineError ValidateSortingRun(const SortingRunConfig& config);
// The arrangement's own checks (also run on the optimiser's result).
EngineError ValidateArrangement(const SortingRunConfig& config, const SortingArrangement& a, const char* where);

// The valve bank of the run's nozzles and valve settings.
ValveBankConfig ValveBankConfigOf(const SortingRunConfig& config);

// Whether the run can ever command a valve: the bar is permanently open, or some particle
// may be classified reject (a reject material, or misclassification > 0). A run that
// cannot fire needs no air field (the worker does not even read a grid file for it).
bool SortingRunCanFire(const SortingRunConfig& config);

// The containers of an arrangement: its boxes across the nozzle bar's span in y, under the
// run's container model.
ContainerCaptureConfig ContainerCaptureConfigOf(const SortingRunConfig& config, const SortingArrangement& a);

// Walls (belt, side walls, chute with side walls; the containers of config.arrangement
// when they are walled), materials, the step, and a domain that holds the containers of
// any arrangement the optimiser may choose.
EngineError BuildSortingModel(const SortingRunConfig& config, const SortingShapes& shapes, dem::DemModel* out);

// The tracker's process noise in a sorting run (m^2/s^3; why: TrackerConfigFor).
inline constexpr double kBeltProcessNoiseAlong = 1.0;
inline constexpr double kBeltProcessNoiseAcross = 0.1;

// The tracking model's config: the camera of config.detection, x_A, v̄ as the velocity
// prior, the measurement sigma max(tracking_measurement_sigma, position_noise, floor), and
// the belt's process noise above.
TrackerConfig TrackerConfigFor(const SortingRunConfig& config, double activation_x, double mean_velocity);

// The adjustment study at one belt velocity, each material at its measured edge velocity
// (per_material_velocity, m/s); representatives are the run's own clump templates (their
// masses and the extremes of their projection areas), so the 2D model sees the particles
// the 3D run feeds. Returns the row of the first reject material (or of the first
// material when none is reject).
EngineError OptimiseArrangement(const SortingRunConfig& config, const SortingShapes& shapes,
                                const std::vector<double>& per_material_velocity, AdjustmentRow* row);
// The extremes over the direction table of the 3D drag law's c_D(phi_perp) times its
// reference area (A_perp, or the volume-equivalent cross-section), at the jet's speed on
// its axis at the target outlet distance: the "area" the 2D model flies a template with.
void EffectiveDragAreas(const SortingRunConfig& config, const ShapeData& shape, double* lo, double* hi);
SortingArrangement ArrangementFromRow(const SortingRunConfig& config, const AdjustmentRow& row);

}  // namespace sorter::engine::sorting

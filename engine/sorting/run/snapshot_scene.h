// The sorter as a sorting run's snapshots draw it (dem::SnapshotScene, written once at the
// end of the run with the arrangement the counted part of the run had): every plate and
// mesh of the DEM scene as quads (triangles as quads with a repeated corner), the two
// containers as the boxes of the walled model (container_walls.h) also when they are
// capture planes, one quad per nozzle outlet, and the bar's air field with every valve
// open sampled on a regular grid over the region the jets reach.
//
// Parts: "belt", "chute", "side_wall", "chute_side_wall", "reject_container",
// "accept_container", and an STL mesh's own name (characters outside [A-Za-z0-9_-] as '_').
#pragma once

#include "engine/dem/transport/particle_snapshot.h"
#include "engine/dem/world/dem_model.h"
#include "engine/fluid/nozzle_bar.h"
#include "engine/sorting/run/container_capture.h"

namespace sorter::engine::sorting {

// Points of the jet grid along its longest axis (the others in proportion): 2 mm cells
// over the default bar's 0.16 m; at most kJetGridAxisPoints^3 / 4 points in all.
inline constexpr int kJetGridAxisPoints = 80;

// `containers_are_walls`: the model's plates already hold the containers (walled model).
dem::SnapshotScene BuildSortingSnapshotScene(const dem::DemModelConfig& model, const ContainerCaptureConfig& containers,
                                             bool containers_are_walls, const fluid::NozzleBar& bar);

// The part a wall's name belongs to (the list above).
std::string SnapshotPartOf(const std::string& wall_name);

}  // namespace sorter::engine::sorting

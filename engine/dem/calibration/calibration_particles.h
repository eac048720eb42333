// The bulk material a calibration experiment is run with, and how an experiment puts it
// into its vessel.
//
// A material is either a clump library (the CT shapes of a real bulk) or, for fast runs
// and tests, single spheres of one radius. Either way it has one code in the pair table
// (seed Tab. 1: "SB" or "B"), which the experiment's walls pair with.
//
// Filling (our choice; the seed pours its samples by hand): clumps start at rest on a
// cubic lattice of spacing 2.1 bounding radii, in z-then-y-then-x order from the bottom,
// with a random orientation and a jitter of 2 % of a bounding radius (so no two runs with
// different seeds stack alike), inside a region the experiment names. The lattice holds
// a packing fraction of about 0.45 for spheres; the bed settles to ~0.6 under gravity
// before anything is measured.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/core/engine_error.h"
#include "engine/core/run_observer.h"
#include "engine/dem/clump/clump_library_io.h"
#include "engine/dem/transport/dem_settings.h"
#include "engine/dem/world/dem_world.h"
#include "engine/geometry/aabb.h"

namespace sorter::engine::dem {

struct CalibrationParticles {
  std::string pair_code = "SB";  // the material's code in the pair table (seed Tab. 1)
  ClumpLibrary library;          // templates to fill with; none = single spheres below
  double sphere_radius = 2.5e-3;     // m, single spheres only, in [0.5e-3, 20e-3]. Default 2.5e-3
  double sphere_density = 2000.0;    // kg/m^3, single spheres only, > 0. Default 2000
};

// InvalidConfig naming `field` (e.g. "static_repose.particles") for a bad library,
// radius or density, or an empty pair code.
EngineError ValidateParticles(const CalibrationParticles& particles, const std::string& field);

// The shapes of a material inside one DemModelConfig.
struct ParticleShapes {
  std::vector<int> shapes;       // indices into DemModelConfig::shapes
  double bounding_radius = 0.0;  // m, largest over the shapes
  double smallest_sphere = 0.0;  // m, smallest sphere radius over the shapes
  double mean_mass = 0.0;        // kg, over the shapes (each is drawn equally often)
};

// Appends the material's shapes, of material index `material`, to *shapes.
ParticleShapes AppendParticleShapes(const CalibrationParticles& particles, int material,
                                    std::vector<ClumpShape>* shapes);

// The model settings every experiment shares, without shapes and walls.
DemModelConfig BaseModelConfig(const DemSettings& dem, double gravity);

// Adds up to `count` clumps at rest on the lattice of the header comment, at the lattice
// points of `region` for which inside(centre) holds and where the clump touches nothing
// (points taken by clumps already there are skipped, so a vessel can be filled in
// batches with settling in between). *placed says how many fitted.
EngineError FillLattice(const ParticleShapes& shapes, const geometry::Aabb& region,
                        const std::function<bool(const Eigen::Vector3d&)>& inside, long long count,
                        uint64_t seed, DemWorld* world, long long* placed);

// Centres and radii of every sphere of the world's clumps that satisfy keep(clump index).
void SphereCentres(const DemModel& model, const DemState& state, const std::function<bool(size_t)>& keep,
                   std::vector<Eigen::Vector3d>* centres, std::vector<double>* radii);

// Steps the world until its time reaches `until` (s); stops early on an error or when the
// observer asks to.
EngineError StepUntil(double until, DemWorld* world, RunObserver& observer);

}  // namespace sorter::engine::dem

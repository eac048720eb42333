// The settled dense bed both DEM benchmarks time (dem_bench, and dem_bed_driver for the
// side-by-side run with LAMMPS, scripts/bench_dem_vs_lammps.sh): spheres of 4.5 mm
// diameter and density 2500 kg/m^3 in an open box (floor and four walls), about ten
// layers deep. A tile of 5000 spheres is poured from a jittered grid and stepped until
// nearly at rest; bigger beds are that tile side by side (2 x 2 for 20k, 2 x 5 for 50k)
// in a wider box, stepped again until the seams where the walls were have closed. This
// costs a fraction of pouring 50k spheres and gives the same kind of random dense bed.
//
// Contact model as LAMMPS's gran/hooke/history with limit_damping: linear spring-dashpot
// normal force cut at zero, tangential spring with history and a Coulomb cap, no rolling
// resistance; COR 0.5, friction 0.5, contact time 5e-4 s, step 1e-5 s, skin 0.5 mm.
#pragma once

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "engine/dem/contact/tangential_coulomb.h"
#include "engine/dem/world/dem_world.h"
#include "engine/geometry/plate.h"

namespace sorter::bench {

struct BedSpec {
  int n = 5000;                // spheres of one tile
  int tiles_x = 1, tiles_y = 1;
  double diameter = 4.5e-3;    // m
  double density = 2500.0;     // kg/m^3
  double restitution = 0.5;    // sphere-sphere and sphere-wall
  double friction = 0.5;       // Coulomb, sphere-sphere and sphere-wall
  double contact_time = 5e-4;  // s
  double time_step = 1e-5;     // s
  double skin = 0.5e-3;        // m, Verlet skin
  double pitch = 1.1;          // grid spacing of the pour, in diameters
  int spheres() const { return n * tiles_x * tiles_y; }
};

// 5000 spheres a tile; `total` must be 5000 k with k = 1, 4 (2 x 2), 10 (2 x 5), or any
// count up to 5000 (one tile of that size).
inline BedSpec SpecFor(int total) {
  BedSpec spec;
  if (total <= 5000 || total % 5000 != 0) {
    spec.n = total;
    return spec;
  }
  const int k = total / 5000;
  int kx = static_cast<int>(std::sqrt(static_cast<double>(k)));
  while (k % kx != 0) --kx;
  spec.tiles_x = kx;
  spec.tiles_y = k / kx;
  return spec;
}

struct Bed {
  BedSpec spec;
  engine::dem::DemModel model;
  std::unique_ptr<engine::dem::DemWorld> world;
  double tile_half = 0.0;       // m, half width of one tile
  double hx = 0.0, hy = 0.0;    // m, half widths of the box (walls at +-hx, +-hy, floor at z = 0)
  double height = 0.0;          // m, wall height
  int settle_steps = 0;
  std::unique_ptr<engine::dem::ClumpSource> source;  // restores the clumps of a tiled bed
};

// Hands a list of clumps to the insert stage once (restoring a bed: no overlap test).
class ListSource : public engine::dem::ClumpSource {
 public:
  explicit ListSource(std::vector<engine::dem::NewClump> clumps) : clumps_(std::move(clumps)) {}
  void Emit(const engine::dem::DemState&, std::vector<engine::dem::NewClump>* out) override {
    out->insert(out->end(), clumps_.begin(), clumps_.end());
    clumps_.clear();
  }

 private:
  std::vector<engine::dem::NewClump> clumps_;
};

// An open box of plates into c (material "W"): the floor at z = 0 and four walls of
// `height` at x = +-hx and y = +-hy, all facing inwards.
inline void AddOpenBox(double hx, double hy, double height, engine::dem::DemModelConfig* c) {
  namespace geometry = engine::geometry;
  auto add = [&](const Eigen::Vector3d& centre, const Eigen::Vector3d& u, const Eigen::Vector3d& v, double hu,
                 double hv) {
    geometry::WallProperties p;
    p.id = geometry::WallId{static_cast<int>(c->walls.plates.size())};
    p.name = "wall" + std::to_string(c->walls.plates.size());
    p.material = std::string("W");  // (not = "W": GCC 12 -O3 warns -Wrestrict falsely on it)
    c->walls.plates.push_back(geometry::MakePlate(centre, u, v, hu, hv, geometry::PlateSides::kOneSided, p));
  };
  const double hz = 0.5 * height;
  add({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, hx, hy);     // floor, normal +z
  add({-hx, 0, hz}, {0, 1, 0}, {0, 0, 1}, hy, hz);  // normal +x
  add({hx, 0, hz}, {0, 0, 1}, {0, 1, 0}, hz, hy);   // normal -x
  add({0, -hy, hz}, {0, 0, 1}, {1, 0, 0}, hz, hx);  // normal +y
  add({0, hy, hz}, {1, 0, 0}, {0, 0, 1}, hx, hz);   // normal -y
}

// Our model's contact coefficients as LAMMPS variables for gran/hooke/history and fix
// wall/gran (F_n = k_n delta - m* gamma_n v_n, F_t = -k_t xi, gamma_t = 0): k_n = m*
// k_n_per_mass for the pair's m* (m_pair) and the wall's (m_wall, the body's mass), k_t =
// k_n 2(1-nu)/(2-nu), gamma_n per unit mass; friction, the box's half widths, skin, step
// and gravity. Used by dem_bed_driver and clump_bed_driver.
inline void WriteLammpsContactVars(FILE* v, const engine::dem::DemModel& model, double m_pair, double m_wall,
                                   double hx, double hy) {
  const auto& pp = model.Pair(0, 0);
  const auto& pw = model.Pair(0, 1);
  const double ratio = engine::TangentialStiffnessRatio(pp.params.poisson_ratio);
  const double kn = m_pair * pp.k_n_per_mass, kn_wall = m_wall * pw.k_n_per_mass;
  std::fprintf(v, "variable kn equal %.17g\nvariable kt equal %.17g\nvariable gn equal %.17g\n", kn, kn * ratio,
               pp.gamma_n_per_mass);
  std::fprintf(v, "variable kn_wall equal %.17g\nvariable kt_wall equal %.17g\nvariable gn_wall equal %.17g\n",
               kn_wall, kn_wall * ratio, pw.gamma_n_per_mass);
  std::fprintf(v, "variable mu equal %.17g\nvariable hx equal %.17g\nvariable hy equal %.17g\n",
               pp.params.sliding_friction, hx, hy);
  std::fprintf(v, "variable skin equal %.17g\nvariable dt equal %.17g\nvariable gravity equal %.17g\n",
               model.config().skin, model.config().time_step, -model.config().gravity.z());
}

// An empty box for spec: model and world.
inline std::unique_ptr<Bed> EmptyBed(const BedSpec& spec, int threads) {
  namespace dem = engine::dem;
  auto bed = std::make_unique<Bed>();
  bed->spec = spec;
  const double r = 0.5 * spec.diameter, pitch = spec.pitch * spec.diameter;
  const int a = static_cast<int>(std::ceil(std::sqrt(spec.n / 10.0)));
  const int layers = (spec.n + a * a - 1) / (a * a);
  bed->tile_half = 0.5 * a * pitch + 0.5 * spec.diameter;
  bed->hx = spec.tiles_x * bed->tile_half;
  bed->hy = spec.tiles_y * bed->tile_half;
  bed->height = (layers + 2) * pitch;
  dem::DemModelConfig c;
  c.materials = {"P", "W"};
  c.shapes = {dem::SingleSphere(r, spec.density, 0)};
  c.pairs.Set("P", "P", {spec.restitution, spec.friction, 0.0});
  c.pairs.Set("P", "W", {spec.restitution, spec.friction, 0.0});
  c.contact_models.rolling = "none";
  c.contact_time = spec.contact_time;
  c.time_step = spec.time_step;
  c.skin = spec.skin;
  AddOpenBox(bed->hx, bed->hy, bed->height, &c);
  if (!dem::DemModel::Build(c, &bed->model).ok()) return nullptr;
  bed->world = std::make_unique<dem::DemWorld>(bed->model, threads);
  return bed;
}

// Steps until the mean speed is below 3 mm/s (kinetic energy per sphere below
// m (3 mm/s)^2 / 2), checked every 500 steps after min_steps, at most max_steps.
// Returns false if a step failed.
inline bool SettleBed(Bed* bed, int min_steps, int max_steps, bool verbose = false) {
  const double r = 0.5 * bed->spec.diameter;
  const double mass = bed->spec.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double limit = bed->spec.spheres() * 0.5 * mass * 9e-6;
  for (int k = 1; k <= max_steps; ++k) {
    if (!bed->world->Step().ok()) return false;
    ++bed->settle_steps;
    if (k % 500 == 0) {
      const double ke = bed->world->KineticEnergy();
      if (verbose) std::fprintf(stderr, "  settle step %d: KE / KE(3 mm/s) = %.3g\n", k, ke / limit);
      if (k >= min_steps && ke < limit) break;
    }
  }
  return true;
}

// One tile of spec.n spheres poured from a jittered grid (about ten layers of a x a,
// a = ceil(sqrt(n / 10))) and settled.
inline std::unique_ptr<Bed> PourTile(BedSpec spec, int threads, bool verbose = false) {
  spec.tiles_x = spec.tiles_y = 1;
  auto bed = EmptyBed(spec, threads);
  if (!bed) return nullptr;
  const double r = 0.5 * spec.diameter, pitch = spec.pitch * spec.diameter, h = bed->tile_half;
  const int a = static_cast<int>(std::ceil(std::sqrt(spec.n / 10.0)));
  // Jitter (below half the gap, so nothing overlaps) so that the columns of the grid do
  // not stay stacked: the bed packs randomly.
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> jitter(-0.045 * spec.diameter, 0.045 * spec.diameter);
  int placed = 0;
  for (int layer = 0; placed < spec.n; ++layer) {
    for (int ix = 0; ix < a && placed < spec.n; ++ix) {
      for (int iy = 0; iy < a && placed < spec.n; ++iy) {
        const Eigen::Vector3d p(-h + spec.diameter + ix * pitch + jitter(rng), -h + spec.diameter + iy * pitch + jitter(rng),
                                1.05 * r + layer * pitch);
        if (!bed->world->AddClump(0, p, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero())
                 .ok()) {
          return nullptr;
        }
        ++placed;
      }
    }
  }
  if (!SettleBed(bed.get(), 2000, 25000, verbose)) return nullptr;
  return bed;
}

// The clumps of a settled bed, and back (a text file, one clump a line).
inline std::vector<engine::dem::NewClump> Clumps(const engine::dem::DemState& s) {
  std::vector<engine::dem::NewClump> out;
  for (size_t k = 0; k < s.size(); ++k) out.push_back({0, s.position[k], s.velocity[k], s.orientation[k], s.body_rate[k]});
  return out;
}
inline bool SaveClumps(const std::vector<engine::dem::NewClump>& clumps, const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  for (const auto& c : clumps) {
    std::fprintf(f, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", c.position.x(),
                 c.position.y(), c.position.z(), c.velocity.x(), c.velocity.y(), c.velocity.z(), c.orientation.w(),
                 c.orientation.x(), c.orientation.y(), c.orientation.z(), c.body_rate.x(), c.body_rate.y(),
                 c.body_rate.z());
  }
  return std::fclose(f) == 0;
}
inline bool LoadClumps(const std::string& path, std::vector<engine::dem::NewClump>* clumps) {
  FILE* f = std::fopen(path.c_str(), "r");
  if (!f) return false;
  double v[13];
  while (std::fscanf(f, "%lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf", v, v + 1, v + 2, v + 3, v + 4, v + 5,
                     v + 6, v + 7, v + 8, v + 9, v + 10, v + 11, v + 12) == 13) {
    clumps->push_back({0, {v[0], v[1], v[2]}, {v[3], v[4], v[5]}, Eigen::Quaterniond(v[6], v[7], v[8], v[9]),
                       {v[10], v[11], v[12]}});
  }
  std::fclose(f);
  return !clumps->empty();
}

// A bed of spec.tiles_x x spec.tiles_y copies of a settled tile (its clumps), stepped
// until the seams where the tile's walls were have closed (and the tangential springs,
// not carried by the copy, have formed again).
inline std::unique_ptr<Bed> TileBed(const std::vector<engine::dem::NewClump>& tile, const BedSpec& spec, int threads,
                                    bool verbose = false) {
  auto bed = EmptyBed(spec, threads);
  if (!bed) return nullptr;
  std::vector<engine::dem::NewClump> clumps;
  for (int tx = 0; tx < spec.tiles_x; ++tx) {
    for (int ty = 0; ty < spec.tiles_y; ++ty) {
      const Eigen::Vector3d shift(-bed->hx + (2 * tx + 1) * bed->tile_half, -bed->hy + (2 * ty + 1) * bed->tile_half, 0);
      for (const auto& c : tile) {
        clumps.push_back(c);
        clumps.back().position += shift;
      }
    }
  }
  bed->source = std::make_unique<ListSource>(std::move(clumps));
  bed->world->AddSource(bed->source.get());
  // One step inserts the clumps; then the bed is a closed scene, as a user's explicit one.
  if (!bed->world->Step().ok()) return nullptr;
  ++bed->settle_steps;
  bed->world->RemoveSource(bed->source.get());
  if (!SettleBed(bed.get(), 2000, 4000, verbose)) return nullptr;
  return bed;
}

}  // namespace sorter::bench

// Our side of scripts/bench_clumps_vs_lammps.sh: multi-sphere clumps of the brick library
// (data/clumps/brick.clumps) poured from a lattice into an open box and stepped under
// gravity, the scene LAMMPS runs with fix rigid/small and pair gran/hooke/history
// (bench/lammps/in.clumps). One run a process: build the lattice, time `steps` steps,
// print one RESULT line with the rate and the physics both codes must agree on (the mean
// height of the clumps' centres of mass and the kinetic energy after the same steps).
//
//   clump_bed_driver --library data/clumps/brick.clumps --clumps 1000 --steps 12000
//                    --threads 1 [--templates 4] [--lammps-dir DIR]
//
// What makes it the same model in both codes:
//  * templates: the --templates clumps of 4 to 10 spheres whose mass is nearest the median
//    of those, each scaled (lengths, a few per cent) to exactly the median mass. LAMMPS's
//    gran/hooke/history has one k_n for every pair, ours k_n = m* k_n_per_mass (the same
//    contact time for every pair): with one clump mass they are the same spring.
//  * mass properties as fix rigid/small computes them from its atoms: each sphere's mass
//    rho 4/3 pi r^3 (overlaps counted twice), the centre of mass and the inertia tensor of
//    the spheres (own 2/5 m r^2 plus the parallel-axis term), diagonalised into the
//    principal frame; the library's own shapes use the union's volume instead
//    (clump_shapes.h).
//  * contact: COR 0.5, friction 0.5, contact time 5e-4 s, step 1e-5 s, skin 0.5 mm,
//    no tangential damping, no rolling resistance; walls with m* = the clump's mass.
//  * the same initial lattice: positions, template of each clump and a random orientation
//    (fixed seed), written as LAMMPS atoms with one molecule id a clump.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "bench/dem_bed.h"
#include "engine/dem/clump/clump_library_io.h"
#include "engine/dem/transport/clump_shapes.h"

namespace {

namespace dem = sorter::engine::dem;
using sorter::engine::ClumpTemplate;

constexpr double kRestitution = 0.5, kFriction = 0.5;
constexpr double kContactTime = 5e-4, kTimeStep = 1e-5, kSkin = 0.5e-3;  // s, s, m
constexpr double kLatticeGap = 1.02;  // lattice pitch in bounding diameters: no overlap in any orientation

double SphereMass(double r, double density) { return density * 4.0 / 3.0 * std::numbers::pi * r * r * r; }

double SummedMass(const ClumpTemplate& t, double density) {
  double m = 0.0;
  for (double r : t.radii) m += SphereMass(r, density);
  return m;
}

// The clump as fix rigid/small sees its atoms (see the header), lengths times `scale`.
dem::ClumpShape SummedSphereShape(const ClumpTemplate& t, double scale, double density) {
  const size_t n = t.radii.size();
  std::vector<double> m(n);
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < n; ++k) {
    m[k] = SphereMass(scale * t.radii[k], density);
    mass += m[k];
    com += m[k] * scale * t.offsets[k];
  }
  com /= mass;
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d d = scale * t.offsets[k] - com;
    const double r = scale * t.radii[k];
    inertia += m[k] * (0.4 * r * r + d.squaredNorm()) * Eigen::Matrix3d::Identity() - m[k] * d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> principal(inertia);
  Eigen::Matrix3d axes = principal.eigenvectors();
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);  // a rotation, not a reflection
  dem::ClumpShape shape;
  shape.name = t.name;
  shape.mass = mass;
  shape.principal_moments = principal.eigenvalues();
  for (size_t k = 0; k < n; ++k) {
    shape.offsets.push_back(axes.transpose() * (scale * t.offsets[k] - com));
    shape.radii.push_back(scale * t.radii[k]);
  }
  return shape;
}

// The --templates clumps of 4 to 10 spheres nearest the median mass, scaled to it.
std::vector<dem::ClumpShape> PickShapes(const sorter::engine::ClumpLibrary& library, int count) {
  std::vector<const ClumpTemplate*> candidates;
  for (const auto& t : library.templates) {
    if (t.sphere_count() >= 4 && t.sphere_count() <= 10) candidates.push_back(&t);
  }
  if (candidates.size() < static_cast<size_t>(count)) return {};
  std::vector<double> masses;
  for (const auto* t : candidates) masses.push_back(SummedMass(*t, library.density));
  std::vector<double> sorted = masses;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  std::vector<size_t> order(candidates.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return std::abs(std::log(masses[a] / median)) < std::abs(std::log(masses[b] / median));
  });
  std::vector<dem::ClumpShape> shapes;
  for (int k = 0; k < count; ++k) {
    const size_t c = order[static_cast<size_t>(k)];
    shapes.push_back(SummedSphereShape(*candidates[c], std::cbrt(median / masses[c]), library.density));
  }
  return shapes;
}

struct Scene {
  dem::DemModel model;
  std::vector<dem::NewClump> clumps;
  double hx = 0.0, height = 0.0;  // m: walls at +-hx (square box), wall height
  int spheres = 0;
};

// The lattice: a x a clumps a layer (a = ceil(sqrt(N / 10)), about ten layers), each at
// rest with a random template and orientation.
bool BuildScene(const std::vector<dem::ClumpShape>& shapes, int n, Scene* scene) {
  double bound = 0.0;
  for (const auto& s : shapes) bound = std::max(bound, dem::BoundingRadius(s));
  const double pitch = 2.0 * bound * kLatticeGap;
  const int a = static_cast<int>(std::ceil(std::sqrt(n / 10.0)));
  const int layers = (n + a * a - 1) / (a * a);
  scene->hx = 0.5 * a * pitch;
  scene->height = (layers + 1) * pitch;
  dem::DemModelConfig c;
  c.materials = {"P", "W"};
  for (auto s : shapes) {
    s.material = 0;
    c.shapes.push_back(s);
  }
  c.pairs.Set("P", "P", {kRestitution, kFriction, 0.0});
  c.pairs.Set("P", "W", {kRestitution, kFriction, 0.0});
  c.contact_models.rolling = "none";
  c.contact_time = kContactTime;
  c.time_step = kTimeStep;
  c.skin = kSkin;
  sorter::bench::AddOpenBox(scene->hx, scene->hx, scene->height, &c);
  const auto built = dem::DemModel::Build(c, &scene->model);
  if (!built.ok()) {
    std::fprintf(stderr, "model: %s\n", built.message.c_str());
    return false;
  }
  std::mt19937_64 rng(20261225);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(shapes.size()) - 1);
  for (int k = 0; k < n; ++k) {
    const int layer = k / (a * a), ix = (k / a) % a, iy = k % a;
    const Eigen::Vector3d p(-scene->hx + (ix + 0.5) * pitch, -scene->hx + (iy + 0.5) * pitch, (layer + 0.5) * pitch);
    Eigen::Quaterniond q(gauss(rng), gauss(rng), gauss(rng), gauss(rng));  // uniform on SO(3)
    q.normalize();
    const int shape = pick(rng);
    scene->clumps.push_back({shape, p, Eigen::Vector3d::Zero(), q, Eigen::Vector3d::Zero()});
    scene->spheres += static_cast<int>(shapes[static_cast<size_t>(shape)].radii.size());
  }
  return true;
}

// LAMMPS: atoms (sphere style) with a molecule id a clump, and our model's coefficients
// (with one clump mass M: k_n = M/2 k_n_per_mass between clumps, M k_n_per_mass at walls).
bool WriteLammps(const Scene& scene, double density, const std::string& dir, int n) {
  const auto& model = scene.model;
  const double mass = model.config().shapes[0].mass;
  double bound = 0.0;
  for (const auto& s : model.config().shapes) bound = std::max(bound, dem::BoundingRadius(s));
  const std::string base = dir + "/clumps_" + std::to_string(n);
  FILE* v = std::fopen((base + ".vars").c_str(), "w");
  if (!v) return false;
  std::fprintf(v, "# from clump_bed_driver: our model's coefficients for %d clumps of mass %.10g kg\n", n, mass);
  sorter::bench::WriteLammpsContactVars(v, model, 0.5 * mass, mass, scene.hx, scene.hx);
  // Ghost atoms must reach across a whole body for rigid/small on several ranks.
  std::fprintf(v, "variable ghost_cutoff equal %.17g\n", 2.0 * bound + 2.0 * model.config().skin);
  std::fclose(v);
  FILE* d = std::fopen((base + ".data").c_str(), "w");
  if (!d) return false;
  const double margin = 0.01;
  std::fprintf(d, "LAMMPS data file: %d clumps of %zu templates on a lattice (clump_bed_driver)\n\n%d atoms\n1 atom types\n\n",
               n, model.config().shapes.size(), scene.spheres);
  std::fprintf(d, "%.10g %.10g xlo xhi\n%.10g %.10g ylo yhi\n%.10g %.10g zlo zhi\n\nAtoms # sphere\n\n",
               -scene.hx - margin, scene.hx + margin, -scene.hx - margin, scene.hx + margin, -margin,
               scene.height + margin);
  int atom = 0;
  for (const auto& c : scene.clumps) {
    const auto& s = model.config().shapes[static_cast<size_t>(c.shape)];
    for (size_t k = 0; k < s.radii.size(); ++k) {
      const Eigen::Vector3d x = c.position + c.orientation * s.offsets[k];
      std::fprintf(d, "%d 1 %.17g %.17g %.17g %.17g %.17g\n", ++atom, 2.0 * s.radii[k], density, x.x(), x.y(), x.z());
    }
  }
  std::fprintf(d, "\nMolecules\n\n");
  atom = 0;
  for (size_t c = 0; c < scene.clumps.size(); ++c) {
    const auto& s = model.config().shapes[static_cast<size_t>(scene.clumps[c].shape)];
    for (size_t k = 0; k < s.radii.size(); ++k) std::fprintf(d, "%d %zu\n", ++atom, c + 1);
  }
  return std::fclose(d) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string library_path = "data/clumps/brick.clumps", lammps_dir;
  int n = 1000, steps = 12000, threads = 1, templates = 4;
  for (int k = 1; k + 1 < argc; k += 2) {
    if (!std::strcmp(argv[k], "--library")) {
      library_path = argv[k + 1];
    } else if (!std::strcmp(argv[k], "--clumps")) {
      n = std::atoi(argv[k + 1]);
    } else if (!std::strcmp(argv[k], "--steps")) {
      steps = std::atoi(argv[k + 1]);
    } else if (!std::strcmp(argv[k], "--threads")) {
      threads = std::atoi(argv[k + 1]);
    } else if (!std::strcmp(argv[k], "--templates")) {
      templates = std::atoi(argv[k + 1]);
    } else if (!std::strcmp(argv[k], "--lammps-dir")) {
      lammps_dir = argv[k + 1];
    } else {
      std::fprintf(stderr, "unknown option %s\n", argv[k]);
      return 2;
    }
  }
  if (n < 1 || steps < 1 || threads < 1 || templates < 1) {
    std::fprintf(stderr,
                 "usage: clump_bed_driver [--library FILE] --clumps N --steps S --threads T [--templates K] "
                 "[--lammps-dir DIR]\n");
    return 2;
  }
  sorter::engine::ClumpLibrary library;
  if (const std::string error = sorter::engine::LoadClumpLibraryFile(library_path, &library); !error.empty()) {
    std::fprintf(stderr, "%s: %s\n", library_path.c_str(), error.c_str());
    return 1;
  }
  const std::vector<dem::ClumpShape> shapes = PickShapes(library, templates);
  if (shapes.empty()) {
    std::fprintf(stderr, "%s has fewer than %d templates of 4 to 10 spheres\n", library_path.c_str(), templates);
    return 1;
  }
  Scene scene;
  if (!BuildScene(shapes, n, &scene)) return 1;
  if (!lammps_dir.empty() && !WriteLammps(scene, library.density, lammps_dir, n)) {
    std::fprintf(stderr, "cannot write to %s\n", lammps_dir.c_str());
    return 1;
  }
  dem::DemWorld world(scene.model, threads);
  for (const auto& c : scene.clumps) {
    if (const auto added = world.AddClump(c.shape, c.position, c.velocity, c.orientation, c.body_rate); !added.ok()) {
      std::fprintf(stderr, "clump: %s\n", added.message.c_str());
      return 1;
    }
  }
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu0 = std::clock();
  for (int k = 0; k < steps; ++k) {
    if (const auto stepped = world.Step(); !stepped.ok()) {
      std::fprintf(stderr, "step %d: %s\n", k, stepped.message.c_str());
      return 1;
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  double mean_z = 0.0;
  for (const auto& p : world.state().position) mean_z += p.z();
  mean_z /= static_cast<double>(world.state().size());
  std::printf(
      "RESULT clumps=%d spheres=%d templates=%zu threads=%d steps=%d seconds=%.4f cpu_percent=%.1f "
      "sphere_steps_per_s=%.6g mean_z=%.9g ke=%.9g clump_mass=%.6g kernel=%s\n",
      n, scene.spheres, shapes.size(), threads, steps, seconds, 100.0 * cpu / seconds / threads,
      static_cast<double>(scene.spheres) * steps / seconds, mean_z, world.KineticEnergy(), shapes[0].mass,
      dem::StepKernelName(world.kernel()));
  const dem::StepProfile& prof = world.profile();
  std::fprintf(stderr, "STAGES threads=%d", threads);
  for (size_t s = 0; s < prof.seconds.size(); ++s) {
    std::fprintf(stderr, " %s=%.1f", dem::StageName(static_cast<dem::Stage>(s)), 1e6 * prof.seconds[s] / steps);
  }
  std::fprintf(stderr, "\n");
  return 0;
}

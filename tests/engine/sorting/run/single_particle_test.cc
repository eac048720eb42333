// Single particles through the adjusted sorter (issue: sorting run, "Must show"): at 0.9,
// 1.9 and 2.9 m/s, with the arrangement the 2D model optimises at that velocity, a reject
// particle that the detection commands a jet for lands in the reject container, an accept
// particle (no activation) in the accept container, and with the jet permanently open a
// reject particle is ejected too. Each material plays both roles (the arrangement is
// optimised for whichever is reject), with its lightest, median and heaviest template.
//
// Tolerance: none; a fate is a category. The particle starts at rest on the belt 3 cm
// before the edge, so it leaves the edge at the belt velocity, which is what the
// arrangement was optimised for (no crossings in a zero warm-up: the belt velocity).
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "engine/dem/transport/clump_shapes.h"
#include "engine/sorting/run/sorting_run.h"
#include "engine/sorting/run/sorting_setup.h"
#include "tests/engine/sorting/run/sorting_test_config.h"

namespace sorter::engine::sorting {
namespace {

using testing::TestSortingConfig;

// Across the belt the particle runs under the centre of nozzle 16 (the bar's slabs start
// at 0.07 - 0.08 m and are 5 mm wide), midway between its two outlets: the plane the 2D
// adjustment model's jet slice is taken in. (At a slab's edge the tiled twin jet is ~25 %
// slower; the mixed-feed runs meet every position.)
constexpr double kNozzleCentreY = -0.01 + 16 * 5e-3 + 2.5e-3;

// Templates of a material by mass: the lightest, the median and the heaviest.
struct ByMass {
  int lightest, median, heaviest;
};
ByMass MassOrder(const SortingMaterial& m) {
  std::vector<std::pair<double, int>> by_mass;
  for (size_t k = 0; k < m.library.templates.size(); ++k) {
    by_mass.push_back({dem::ShapeFromTemplate(m.library.templates[k], m.library.density, 0).mass, static_cast<int>(k)});
  }
  std::sort(by_mass.begin(), by_mass.end());
  return {by_mass.front().second, by_mass[by_mass.size() / 2].second, by_mass.back().second};
}

// The config with `reject_material` (0 brick, 1 sand-lime brick) as the reject class and
// the arrangement optimised for it at v (the particle velocity of a particle resting on
// the belt).
SortingRunConfig AdjustedConfig(double v, int reject_material) {
  SortingRunConfig c = TestSortingConfig(v);
  c.materials[0].reject = reject_material == 0;
  c.materials[1].reject = reject_material == 1;
  c.mass_flow = 0.0;
  c.warmup = 0.0;
  c.duration = 0.45;
  c.model = SortingModelKind::kLineScan;
  c.detection.mean_particle_velocity = v;
  const SortingShapes shapes = BuildSortingShapes(c);
  AdjustmentRow row;
  const EngineError e = OptimiseArrangement(c, shapes, {v, v}, &row);
  EXPECT_TRUE(e.ok()) << e.message;
  c.arrangement = ArrangementFromRow(c, row);
  c.arrangement_source = ArrangementSource::kExplicit;
  return c;
}

std::string FateOf(SortingRunConfig c, int material, int template_index, bool open) {
  c.valves.permanently_open = open;
  const SortingMaterial& m = c.materials[material];
  const dem::ClumpShape shape = dem::ShapeFromTemplate(m.library.templates[template_index], m.library.density, 0);
  double lowest = 0.0;
  for (size_t k = 0; k < shape.radii.size(); ++k) lowest = std::min(lowest, shape.offsets[k].z() - shape.radii[k]);
  SortingParticle p;
  p.material = material;
  p.template_index = template_index;
  p.position = Eigen::Vector3d(-0.03, kNozzleCentreY, -lowest + 1e-5);
  p.velocity = Eigen::Vector3d(c.geometry.belt_velocity, 0.0, 0.0);
  c.particles = {p};
  SortingRunResult r;
  const EngineError e = RunSorting(c, NullObserver(), &r);
  EXPECT_TRUE(e.ok()) << e.message;
  if (r.fates.size() != 1) return "no fate";
  return r.fates[0].fate;
}

class SingleParticle : public ::testing::TestWithParam<double> {};

TEST_P(SingleParticle, RejectIsEjectedAndAcceptFallsThrough) {
  const double v = GetParam();
  for (int reject = 0; reject < 2; ++reject) {
    const SortingRunConfig c = AdjustedConfig(v, reject);
    const int accept = 1 - reject;
    const ByMass r = MassOrder(c.materials[reject]);
    for (int k : {r.lightest, r.median, r.heaviest}) {
      EXPECT_EQ(FateOf(c, reject, k, true), "reject_container")
          << c.materials[reject].name << " (reject) template " << k << " at " << v << " m/s, permanently open";
      EXPECT_EQ(FateOf(c, reject, k, false), "reject_container")
          << c.materials[reject].name << " (reject) template " << k << " at " << v << " m/s, pulsed";
    }
    const ByMass a = MassOrder(c.materials[accept]);
    for (int k : {a.lightest, a.median, a.heaviest}) {
      EXPECT_EQ(FateOf(c, accept, k, false), "accept_container")
          << c.materials[accept].name << " (accept) template " << k << " at " << v << " m/s";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(BeltVelocities, SingleParticle, ::testing::Values(0.9, 1.9, 2.9));

}  // namespace
}  // namespace sorter::engine::sorting

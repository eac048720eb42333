#include "engine/adjust/genetic_algorithm.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sorter::engine {
namespace {

BatchObjective ShiftedSphere() {
  return [](const std::vector<Genome>& pop, std::vector<double>* values) {
    for (size_t i = 0; i < pop.size(); ++i) {
      const Genome& g = pop[i];
      (*values)[i] = std::pow(g[0] - 0.3, 2) + std::pow(g[1] + 1.2, 2) + std::pow(g[2] - 2.0, 2);
    }
  };
}

TEST(GeneticAlgorithm, FindsTheMinimumOfABoundedSphere) {
  GaConfig c;
  const GaResult r = MinimizeGa(ShiftedSphere(), {-5, -5, -5}, {5, 5, 5}, c, 42, {}, nullptr);
  EXPECT_NEAR(r.best[0], 0.3, 1e-2);
  EXPECT_NEAR(r.best[1], -1.2, 1e-2);
  EXPECT_NEAR(r.best[2], 2.0, 1e-2);
  EXPECT_GE(r.generations, c.min_generations);
  EXPECT_LE(r.generations, c.max_generations);
  // Elites keep their values: each generation evaluates only the newcomers.
  EXPECT_EQ(r.evaluations, c.population + static_cast<long long>(c.population - c.elite_count) * r.generations);
  // Elitism: the best never gets worse.
  for (size_t i = 1; i < r.best_history.size(); ++i) EXPECT_LE(r.best_history[i], r.best_history[i - 1]);
}

TEST(GeneticAlgorithm, RespectsBoundsWhenTheOptimumLiesOutside) {
  GaConfig c;
  c.population = 60;
  const GaResult r = MinimizeGa(ShiftedSphere(), {1, -5, -5}, {5, 5, 5}, c, 1, {}, nullptr);
  EXPECT_GE(r.best[0], 1.0);
  EXPECT_NEAR(r.best[0], 1.0, 1e-2);
}

TEST(GeneticAlgorithm, SameSeedSameResultDifferentSeedDifferentPath) {
  GaConfig c;
  c.population = 50;
  const GaResult a = MinimizeGa(ShiftedSphere(), {-5, -5, -5}, {5, 5, 5}, c, 7, {}, nullptr);
  const GaResult b = MinimizeGa(ShiftedSphere(), {-5, -5, -5}, {5, 5, 5}, c, 7, {}, nullptr);
  const GaResult d = MinimizeGa(ShiftedSphere(), {-5, -5, -5}, {5, 5, 5}, c, 8, {}, nullptr);
  EXPECT_EQ(a.best, b.best);
  EXPECT_EQ(a.best_history, b.best_history);
  EXPECT_NE(a.best, d.best);
}

TEST(GeneticAlgorithm, WarmStartBeginsNearThePreviousOptimum) {
  GaConfig c;
  c.population = 50;
  c.max_generations = 30;
  const GaResult cold = MinimizeGa(ShiftedSphere(), {-5, -5, -5}, {5, 5, 5}, c, 3, {}, nullptr);
  c.max_generations = 1;
  c.min_generations = 1;
  const GaResult warm = MinimizeGa(ShiftedSphere(), {-5, -5, -5}, {5, 5, 5}, c, 4, cold.final_population, nullptr);
  EXPECT_LT(warm.best_value, 1e-3);
}

TEST(GeneticAlgorithm, StopCallbackEndsTheRun) {
  GaConfig c;
  c.population = 20;
  const GaResult r =
      MinimizeGa(ShiftedSphere(), {-5, -5, -5}, {5, 5, 5}, c, 1, {}, [](int gen, double) { return gen >= 3; });
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(r.generations, 3);
}

}  // namespace
}  // namespace sorter::engine

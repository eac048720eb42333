#include "engine/adjust/genetic_algorithm.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace sorter::engine {

uint64_t SplitMix64::Next() {
  uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double SplitMix64::Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

double SplitMix64::Normal() {
  double u1 = Uniform();
  while (u1 <= 0.0) u1 = Uniform();
  const double u2 = Uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
}

uint64_t MixSeed(uint64_t a, uint64_t b) {
  SplitMix64 m(a ^ (b * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull));
  return m.Next();
}

namespace {

Genome RandomGenome(SplitMix64& rng, const Genome& lo, const Genome& hi) {
  Genome g(lo.size());
  for (size_t i = 0; i < lo.size(); ++i) g[i] = rng.Uniform(lo[i], hi[i]);
  return g;
}

void Clip(Genome* g, const Genome& lo, const Genome& hi) {
  for (size_t i = 0; i < g->size(); ++i) (*g)[i] = std::clamp((*g)[i], lo[i], hi[i]);
}

}  // namespace

GaResult MinimizeGa(const BatchObjective& objective, const Genome& lo, const Genome& hi, const GaConfig& config,
                    uint64_t seed, const std::vector<Genome>& initial, const GenerationCallback& on_generation) {
  SplitMix64 rng(seed);
  const int n = std::max(config.population, 4);
  const size_t dims = lo.size();

  std::vector<Genome> population;
  population.reserve(n);
  if (!initial.empty()) {
    const int keep = std::min<int>(static_cast<int>(initial.size()),
                                   static_cast<int>(std::lround(n * (1.0 - config.immigrant_fraction))));
    for (int i = 0; i < keep; ++i) {
      Genome g = initial[i];
      g.resize(dims);
      Clip(&g, lo, hi);
      population.push_back(std::move(g));
    }
  }
  while (static_cast<int>(population.size()) < n) population.push_back(RandomGenome(rng, lo, hi));

  GaResult result;
  std::vector<double> values(n);
  std::vector<int> order(n);
  // The first `keep` individuals are elites whose values are already known: only the
  // others are evaluated (the objective is deterministic).
  auto evaluate_and_rank = [&](int keep) {
    if (keep == 0) {
      objective(population, &values);
    } else {
      const std::vector<Genome> fresh(population.begin() + keep, population.end());
      std::vector<double> fresh_values(fresh.size());
      objective(fresh, &fresh_values);
      std::copy(fresh_values.begin(), fresh_values.end(), values.begin() + keep);
    }
    result.evaluations += n - keep;
    for (double& v : values) {
      if (!std::isfinite(v)) v = std::numeric_limits<double>::max();
    }
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return values[a] < values[b]; });
  };
  auto tournament = [&]() -> const Genome& {
    int best = rng.Index(n);
    for (int k = 1; k < config.tournament_size; ++k) {
      const int c = rng.Index(n);
      if (values[c] < values[best]) best = c;
    }
    return population[best];
  };

  evaluate_and_rank(0);
  const int elites = std::clamp(config.elite_count, 1, n - 1);
  std::vector<double> elite_values(elites);
  for (int gen = 1; gen <= config.max_generations; ++gen) {
    std::vector<Genome> next;
    next.reserve(n);
    for (int i = 0; i < elites; ++i) {
      next.push_back(population[order[i]]);
      elite_values[i] = values[order[i]];
    }
    const int crossovers = static_cast<int>(std::lround((n - elites) * config.crossover_fraction));
    const double shrink = 1.0 - static_cast<double>(gen - 1) / config.max_generations;
    for (int i = 0; i < n - elites; ++i) {
      Genome child;
      if (i < crossovers) {
        const Genome& a = tournament();
        const Genome& b = tournament();
        child.resize(dims);
        for (size_t d = 0; d < dims; ++d) child[d] = a[d] + rng.Uniform(-0.25, 1.25) * (b[d] - a[d]);
      } else {
        child = tournament();
        for (size_t d = 0; d < dims; ++d) child[d] += config.mutation_scale * shrink * (hi[d] - lo[d]) * rng.Normal();
      }
      Clip(&child, lo, hi);
      next.push_back(std::move(child));
    }
    population = std::move(next);
    std::copy(elite_values.begin(), elite_values.end(), values.begin());
    evaluate_and_rank(elites);
    result.generations = gen;
    result.best_history.push_back(values[order[0]]);
    if (on_generation && on_generation(gen, values[order[0]])) {
      result.stopped = true;
      break;
    }
    if (gen >= config.min_generations && gen > config.stall_generations) {
      const double before = result.best_history[gen - 1 - config.stall_generations];
      const double now = result.best_history[gen - 1];
      if (before - now <= config.function_tolerance * std::max(1.0, std::abs(now))) break;
    }
  }
  result.best = population[order[0]];
  result.best_value = values[order[0]];
  for (int i : order) result.final_population.push_back(population[i]);
  return result;
}

}  // namespace sorter::engine

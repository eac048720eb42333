// A real-coded genetic algorithm with box bounds, as the seed used MATLAB's `ga`
// (population 300, at least 30 generations, function tolerance 1e-6).
//
// Each generation: the `elite_count` best survive unchanged; of the rest, a
// `crossover_fraction` are children of two tournament-selected parents (blend crossover,
// BLX-0.25, per gene), the others are Gaussian mutants of one parent whose spread shrinks
// linearly over `max_generations`. Children are clipped to the bounds.
// Stop: after `min_generations`, when the best value improved by less than
// function_tolerance * max(1, |best|) over the last `stall_generations` generations (the
// same test as MATLAB's FunctionTolerance), or at `max_generations`.
//
// Determinism: all random draws happen on the calling thread from one seeded SplitMix64
// stream; only the evaluation of a generation runs in parallel, each individual writing its
// own slot, so results do not depend on the number of threads.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

namespace sorter::engine {

struct GaConfig {
  int population = 300;
  int min_generations = 30;
  int max_generations = 50;
  int stall_generations = 10;
  double function_tolerance = 1e-6;
  double crossover_fraction = 0.8;
  int elite_count = 6;
  int tournament_size = 2;
  double mutation_scale = 0.1;     // initial mutation sigma as a fraction of each range
  double immigrant_fraction = 0.3; // of a warm-start population replaced by random individuals
};

using Genome = std::vector<double>;

struct GaResult {
  Genome best;
  double best_value = 0.0;
  int generations = 0;
  long long evaluations = 0;
  std::vector<Genome> final_population;  // sorted best first; warm-starts the next problem
  std::vector<double> best_history;       // best value after each generation
  bool stopped = false;                   // the stop callback asked to end early
};

// Evaluates a whole generation: values[i] = f(population[i]).
using BatchObjective = std::function<void(const std::vector<Genome>& population, std::vector<double>* values)>;
// Called after every generation with (generation, best value); returning true stops.
using GenerationCallback = std::function<bool(int generation, double best_value)>;

// Small, fast, portable random source (the standard distributions are not the same on
// every standard library, and results must not depend on it).
class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t seed) : state_(seed) {}
  uint64_t Next();
  double Uniform();                 // [0, 1)
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  double Normal();                  // standard normal, Box-Muller
  int Index(int n) { return static_cast<int>(Uniform() * n) % n; }

 private:
  uint64_t state_;
};

uint64_t MixSeed(uint64_t a, uint64_t b);

GaResult MinimizeGa(const BatchObjective& objective, const Genome& lower, const Genome& upper, const GaConfig& config,
                    uint64_t seed, const std::vector<Genome>& initial_population,
                    const GenerationCallback& on_generation);

}  // namespace sorter::engine

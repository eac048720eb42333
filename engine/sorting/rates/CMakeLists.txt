# Fates and rates of a sorting run (PHYSICS.md §5): the fate counter, TNR/TPR with Wilson
# intervals, mass recovery and purity, and the running estimates against run time.
# Standard library only (plus the engine's header-only error type).
add_library(sorter_sorting_rates STATIC particle_fate.cc wilson_interval.cc fate_counter.cc sorting_rates.cc
  rate_series.cc)
target_include_directories(sorter_sorting_rates PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_sorting_rates PUBLIC sorter_state_stream)

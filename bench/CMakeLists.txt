# Benchmarks (never timed tests). Run: scripts/bench.sh or build/bench/adjustment_bench.
add_executable(adjustment_bench adjustment_bench.cc)
target_link_libraries(adjustment_bench PRIVATE sorter_engine benchmark::benchmark)

add_executable(dem_bench dem_bench.cc)
target_link_libraries(dem_bench PRIVATE sorter_dem_world benchmark::benchmark)

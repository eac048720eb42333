# Benchmarks (never timed tests). Run: scripts/bench.sh or build/bench/adjustment_bench.
add_executable(adjustment_bench adjustment_bench.cc)
target_link_libraries(adjustment_bench PRIVATE sorter_engine benchmark::benchmark)

# DEM throughput on a settled bed (dem_bed.h), and our side of the LAMMPS comparison
# (scripts/bench_dem_vs_lammps.sh).
add_executable(dem_bench dem_bench.cc)
target_link_libraries(dem_bench PRIVATE sorter_dem_world benchmark::benchmark)
add_executable(dem_bed_driver dem_bed_driver.cc)
target_link_libraries(dem_bed_driver PRIVATE sorter_dem_world)
# Our side of scripts/bench_clumps_vs_lammps.sh (the library's clumps against fix rigid/small).
add_executable(clump_bed_driver clump_bed_driver.cc)
target_link_libraries(clump_bed_driver PRIVATE sorter_dem_world sorter_dem_clump sorter_dem_transport)

# What leaving out unused subsystems saves: a never-firing sorting run with and without
# pruning, and the grid air field such a run no longer reads.
add_executable(sorting_pruning_bench sorting_pruning_bench.cc)
target_link_libraries(sorting_pruning_bench PRIVATE sorter_sorting_run sorter_storage benchmark::benchmark)

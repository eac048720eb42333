# The sorting run (PHYSICS.md §5, §7): DEM transport plus detection, valves, jets with
# drag, containers and fates. Eigen and OpenMP only, like the rest of the engine.
add_library(sorter_sorting_run STATIC
  sorting_names.cc
  sorting_shapes.cc
  sorting_setup.cc
  container_capture.cc
  container_walls.cc
  flight_recheck.cc
  jet_drag_forcing.cc
  feed_occupancy.cc
  shadow_predictions.cc
  snapshot_scene.cc
  sorting_run.cc)
target_include_directories(sorter_sorting_run PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_sorting_run PUBLIC sorter_dem_transport sorter_fluid sorter_sorting_valves
  sorter_sorting_rates sorter_sorting_detection sorter_engine)

# The convergence run kind (issue 5): work-precision tables of the 2D flight, a 3D
# ejection, a collision and a short sorting run. Eigen and OpenMP only, like the engine.
add_library(sorter_convergence STATIC
  observed_order.cc
  flight_2d_convergence.cc
  ejection_convergence.cc
  collision_convergence.cc
  sorting_convergence.cc
  convergence_run.cc)
target_include_directories(sorter_convergence PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_convergence PUBLIC sorter_sorting_run sorter_dem_world sorter_fluid sorter_engine)

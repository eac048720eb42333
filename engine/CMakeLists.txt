# The simulation library. It depends on Eigen and OpenMP only: no gRPC, protobuf, SQLite
# or HDF5 (DESIGN.md §1); the worker maps service types onto these config structs.
add_library(sorter_engine STATIC
  core/run_observer.cc
  fluid/jet_source.cc
  fluid/twin_jet.cc
  adjust/integrators.cc
  adjust/sorter_geometry_2d.cc
  adjust/flight_2d.cc
  adjust/representative_particles.cc
  adjust/objective.cc
  adjust/genetic_algorithm.cc
  adjust/adjustment_table.cc
  adjust/adjustment_study.cc
  adjust/seed_materials.cc)
target_include_directories(sorter_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_engine PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX sorter_state_stream)

# Checkpoint state as bytes (core/state_stream.h, docs/checkpoints.md): standard library
# only, so that every part (valves, rates, the DEM world) can save and load its state.
add_library(sorter_state_stream STATIC core/state_stream.cc)
target_include_directories(sorter_state_stream PUBLIC ${PROJECT_SOURCE_DIR})

# DEM building blocks (issue: DEM engine). Each is its own small library so that its
# parts can grow independently; all depend on Eigen only.
# SORTER_ENGINE_ONLY (developer switch) builds a subset, e.g. "geometry;dem/world"; left
# empty, every part is built (a plain variable, so a new part reaches old build dirs).
set(SORTER_ENGINE_ONLY "" CACHE STRING "engine parts to build alone (developer switch); empty = all")
set(SORTER_ENGINE_PARTS geometry dem/neighbor dem/motion dem/contact dem/clump dem/world dem/transport dem/calibration dem/scene
    fluid sorting/valves sorting/rates sorting/detection sorting/run runs/convergence)
if(SORTER_ENGINE_ONLY)
  set(SORTER_ENGINE_PARTS ${SORTER_ENGINE_ONLY})
endif()
set(SORTER_ENGINE_PARTS ${SORTER_ENGINE_PARTS} PARENT_SCOPE)
foreach(part ${SORTER_ENGINE_PARTS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

# The git commit every binary's --version names (engine/core/build_info.h), regenerated at
# each build and rewritten only when it changes.
set(SORTER_BUILD_INFO_CC ${CMAKE_BINARY_DIR}/generated/build_info.cc)
add_custom_target(sorter_build_info_gen
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${SORTER_BUILD_INFO_CC}
          -P ${PROJECT_SOURCE_DIR}/cmake/write_build_info.cmake
  BYPRODUCTS ${SORTER_BUILD_INFO_CC}
  COMMENT "" VERBATIM)
add_library(sorter_build_info STATIC ${SORTER_BUILD_INFO_CC})
add_dependencies(sorter_build_info sorter_build_info_gen)
target_include_directories(sorter_build_info PUBLIC ${PROJECT_SOURCE_DIR})

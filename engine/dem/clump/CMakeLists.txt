# Clumped-sphere particle templates (PHYSICS.md §2): the template type, its mass
# properties and drag shape data by deterministic sampling, the direction table drag
# interpolates on, the plain-text library format and the seeded library generator.
# Depends on Eigen only.
add_library(sorter_dem_clump STATIC
  clump_template.cc
  direction_table.cc
  mass_properties.cc
  shape_data.cc
  clump_library_io.cc
  clump_generator.cc)
target_include_directories(sorter_dem_clump PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_dem_clump PUBLIC Eigen3::Eigen)

# The generator tool that regenerates data/clumps/ (it lives in tools/ but is built with
# this library so that no other CMake file needs to know about it).
add_subdirectory(${PROJECT_SOURCE_DIR}/tools/clump_library ${CMAKE_BINARY_DIR}/tools/clump_library)

# DEM contact laws (PHYSICS.md §3): small sub-models behind a registry (STYLE.md 6).
# Eigen only; engine_error.h is header-only and reached through the include path.
add_library(sorter_dem_contact STATIC
  contact_geometry.cc
  normal_linear.cc
  normal_hertz.cc
  tangential_coulomb.cc
  rolling_constant_torque.cc
  rolling_elastic_plastic.cc
  contact_model_registry.cc
  contact_law.cc
  material_pairs.cc)
target_include_directories(sorter_dem_contact PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_dem_contact PUBLIC Eigen3::Eigen)

add_library(sorter_dem_world STATIC dem_model.cc dem_world.cc dem_world_contacts.cc dem_world_order.cc dem_world_state.cc
  dem_world_uniform.cc)
target_include_directories(sorter_dem_world PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_dem_world PUBLIC sorter_dem_contact sorter_dem_neighbor sorter_dem_motion sorter_geometry
  Eigen3::Eigen OpenMP::OpenMP_CXX sorter_state_stream)

add_library(sorter_dem_neighbor STATIC verlet_list.cc)
target_include_directories(sorter_dem_neighbor PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_dem_neighbor PUBLIC Eigen3::Eigen)

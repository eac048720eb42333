add_library(sorter_dem_neighbor STATIC verlet_list.cc)
target_include_directories(sorter_dem_neighbor PUBLIC ${PROJECT_SOURCE_DIR})
# OpenMP: the displacement check and the rebuild run on the world's threads.
target_link_libraries(sorter_dem_neighbor PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)

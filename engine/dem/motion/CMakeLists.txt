add_library(sorter_dem_motion STATIC rigid_body.cc)
target_include_directories(sorter_dem_motion PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_dem_motion PUBLIC Eigen3::Eigen)

# The scene run kind: generic DEM experiments (explicit particles and walls) on the DEM
# world. Uses the built-in clump libraries and the shared DEM settings of dem/transport.
add_library(sorter_dem_scene STATIC scene_shapes.cc scene_run.cc)
target_include_directories(sorter_dem_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_dem_scene PUBLIC sorter_dem_world sorter_dem_clump sorter_dem_transport Eigen3::Eigen)

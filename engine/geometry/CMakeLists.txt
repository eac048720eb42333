# Wall geometry for the DEM (PHYSICS.md §1): plates, boxes, triangle meshes, STL import,
# sphere-wall contact queries and the sorter's default scene. Eigen only.
add_library(sorter_geometry STATIC
  plate.cc
  box.cc
  closest_point.cc
  triangle_mesh.cc
  sphere_wall_contact.cc
  stl_reader.cc
  sorter_scene_geometry.cc)
target_include_directories(sorter_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_geometry PUBLIC Eigen3::Eigen)

# The nozzle bar's 3D air field and the drag law (PHYSICS.md §4): the single-nozzle field
# interface with the analytic twin jet and the rectilinear grid field, the CSV importer of
# CFD exports, the bar that tiles one field along y, and the drag coefficient with its
# exact-relaxation integrator. Eigen only, plus sorter_engine for TwinJet (twin_jet.h, which
# the 2D adjustment model shares and which stays in sorter_engine).
add_library(sorter_fluid STATIC
  analytic_twin_jet_field.cc
  grid_field.cc
  grid_from_points.cc
  csv_field_columns.cc
  csv_field_import.cc
  nozzle_bar.cc
  drag_law.cc
  drag_relaxation.cc)
target_include_directories(sorter_fluid PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_fluid PUBLIC sorter_engine Eigen3::Eigen)

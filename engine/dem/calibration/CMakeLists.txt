# Calibration experiments on the DEM world (seed Appendix A): static repose, rotating
# drum, plate impact, and the parameter ranges a calibration varies.
add_library(sorter_dem_calibration STATIC
  calibration_particles.cc
  surface_fit.cc
  lifted_cylinder.cc
  drum_walls.cc
  parameter_range.cc
  static_repose.cc
  rotating_drum.cc
  plate_impact.cc
  nelder_mead.cc
  calibration_run.cc
  calibration_config.cc)
target_include_directories(sorter_dem_calibration PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_dem_calibration PUBLIC sorter_dem_transport sorter_dem_world sorter_dem_clump
  Eigen3::Eigen OpenMP::OpenMP_CXX)

# The one scenario compiler (DESIGN.md §6): validation of sorter.v1.Scenario with field-path
# errors, its compilation into the engine's run configs (the *_convert files, used by the
# worker to run and by the server to estimate), the cost estimate every quota reads, and
# the policy of which server files a scenario may name. The server links it without the
# DEM solver: only the config structs and the few engine functions the compiler calls are
# pulled from the engine's static libraries.
add_library(sorter_scenario STATIC
  asset_policy.cc
  validation_checker.cc
  scenario_validation.cc
  dem_settings_validation.cc
  transport_validation.cc
  sorting_validation.cc
  lift_validation.cc
  sweep_validation.cc
  sweep_expansion.cc
  scene_validation.cc
  calibration_validation.cc
  convergence_validation.cc
  scenario_convert.cc
  dem_settings_convert.cc
  transport_convert.cc
  scene_convert.cc
  sorting_convert.cc
  calibration_convert.cc
  convergence_convert.cc
  run_kinds.cc
  run_compilers.cc
  compile.cc
  job_cost.cc)
target_include_directories(sorter_scenario PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_scenario PUBLIC sorter_proto sorter_storage sorter_engine sorter_dem_transport
  sorter_dem_scene sorter_sorting_run sorter_dem_calibration sorter_convergence sorter_dem_contact)
# Asset digests (asset_policy.h AssetDigestOf): SHA-256 from OpenSSL's libcrypto.
find_package(OpenSSL REQUIRED)
target_link_libraries(sorter_scenario PUBLIC OpenSSL::Crypto)

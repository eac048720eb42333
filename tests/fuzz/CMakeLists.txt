# libFuzzer targets (clang only; configured by scripts/fuzz.sh with -DSORTER_FUZZ=ON in a
# build folder of their own). The whole build there has ASan and UBSan (top-level
# CMakeLists.txt); coverage instrumentation for the fuzzer is on the code under test only:
# the scenario compiler (scenario/: validation, compilation, cost), compiled here from its sources
# so that nothing of the gRPC services, the job store or the HTTP server is built.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SORTER_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14")
endif()

set(SORTER_FUZZ_SERVER_SOURCES
  validation_checker.cc scenario_validation.cc dem_settings_validation.cc transport_validation.cc
  sorting_validation.cc sweep_validation.cc sweep_expansion.cc scene_validation.cc calibration_validation.cc
  convergence_validation.cc lift_validation.cc asset_policy.cc run_kinds.cc run_compilers.cc compile.cc job_cost.cc)
set(SORTER_FUZZ_WORKER_SOURCES
  scenario_convert.cc dem_settings_convert.cc transport_convert.cc scene_convert.cc sorting_convert.cc
  calibration_convert.cc convergence_convert.cc)
list(TRANSFORM SORTER_FUZZ_SERVER_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/scenario/)
list(TRANSFORM SORTER_FUZZ_WORKER_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/scenario/)

add_library(sorter_fuzz_subject STATIC ${SORTER_FUZZ_SERVER_SOURCES} ${SORTER_FUZZ_WORKER_SOURCES})
target_include_directories(sorter_fuzz_subject PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(sorter_fuzz_subject PRIVATE -fsanitize=fuzzer-no-link)
target_link_libraries(sorter_fuzz_subject PUBLIC sorter_proto sorter_storage sorter_engine sorter_dem_transport
  sorter_dem_scene sorter_sorting_run sorter_dem_calibration sorter_convergence sorter_dem_contact)
find_package(OpenSSL REQUIRED)
target_link_libraries(sorter_fuzz_subject PUBLIC OpenSSL::Crypto)

add_executable(scenario_fuzzer scenario_fuzzer.cc)
target_compile_options(scenario_fuzzer PRIVATE -fsanitize=fuzzer)
target_link_options(scenario_fuzzer PRIVATE -fsanitize=fuzzer)
target_link_libraries(scenario_fuzzer PRIVATE sorter_fuzz_subject protobuf::libprotobuf)
set_target_properties(scenario_fuzzer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

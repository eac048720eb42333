# End to end on loopback: real sorterd and sorter-worker processes, real SQLite and HDF5
# files, real gRPC clients (the C++ stubs and the sorterctl binary).
if(TARGET sorterd AND TARGET sorterctl)
  add_executable(e2e_tests server_process.cc e2e_test.cc)
  target_link_libraries(e2e_tests PRIVATE sorter_worker_lib sorter_proto grpc_health_proto GTest::gtest_main)
  add_dependencies(e2e_tests sorterd sorter-worker sorterctl)
  target_compile_definitions(e2e_tests PRIVATE
    SORTERD_PATH="$<TARGET_FILE:sorterd>"
    SORTERCTL_PATH="$<TARGET_FILE:sorterctl>"
    SORTER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
  gtest_discover_tests(e2e_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS e2e TIMEOUT 300)

  # The transport run kind end to end (a real DEM run of scenarios/small_transport.json).
  add_executable(e2e_transport_tests server_process.cc e2e_transport_test.cc)
  target_link_libraries(e2e_transport_tests PRIVATE sorter_worker_lib sorter_proto GTest::gtest_main)
  add_dependencies(e2e_transport_tests sorterd sorter-worker sorterctl)
  target_compile_definitions(e2e_transport_tests PRIVATE
    SORTERCTL_PATH="$<TARGET_FILE:sorterctl>"
    SORTERD_PATH="$<TARGET_FILE:sorterd>"
    SORTER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
  gtest_discover_tests(e2e_transport_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS e2e TIMEOUT 300)
endif()

# The scene run kind through the sorter-sim binary (scenarios/scenes).
if(TARGET sorter-sim)
  add_executable(scene_sim_tests scene_sim_test.cc)
  target_link_libraries(scene_sim_tests PRIVATE sorter_proto GTest::gtest_main)
  target_include_directories(scene_sim_tests PRIVATE ${PROJECT_SOURCE_DIR})
  add_dependencies(scene_sim_tests sorter-sim)
  target_compile_definitions(scene_sim_tests PRIVATE
    SORTER_SIM_PATH="$<TARGET_FILE:sorter-sim>"
    SORTER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
  gtest_discover_tests(scene_sim_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics TIMEOUT 300)
endif()

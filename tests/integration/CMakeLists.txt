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
endif()

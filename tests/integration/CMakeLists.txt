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

  # The sorting run kind end to end (scenarios/small_sorting.json, a few seconds of DEM),
  # ListActivations and sorterctl's `results` and `activations`.
  add_executable(e2e_sorting_tests server_process.cc e2e_sorting_test.cc)
  target_link_libraries(e2e_sorting_tests PRIVATE sorter_worker_lib sorter_proto GTest::gtest_main)
  add_dependencies(e2e_sorting_tests sorterd sorter-worker sorterctl)
  target_compile_definitions(e2e_sorting_tests PRIVATE
    SORTERCTL_PATH="$<TARGET_FILE:sorterctl>"
    SORTERD_PATH="$<TARGET_FILE:sorterd>"
    SORTER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
  gtest_discover_tests(e2e_sorting_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS e2e TIMEOUT 120)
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

# The sweep run kind end to end: scenarios/small_sweep.json on real processes, cancel, and
# the aggregation a restarted sorterd finishes (the store is edited while it is down).
if(TARGET sorterd AND TARGET sorterctl)
  add_executable(e2e_sweep_tests server_process.cc e2e_sweep_test.cc)
  target_link_libraries(e2e_sweep_tests PRIVATE sorter_storage sorter_proto GTest::gtest_main)
  target_include_directories(e2e_sweep_tests PRIVATE ${PROJECT_SOURCE_DIR})
  add_dependencies(e2e_sweep_tests sorterd sorter-worker sorterctl)
  target_compile_definitions(e2e_sweep_tests PRIVATE
    SORTERD_PATH="$<TARGET_FILE:sorterd>"
    SORTERCTL_PATH="$<TARGET_FILE:sorterctl>"
    SORTER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
  gtest_discover_tests(e2e_sweep_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS e2e TIMEOUT 300)
endif()

# The dashboard in headless Chromium against a real sorterd holding a finished
# small_sorting job: the numbers shown against GetResults/ListActivations, and
# screenshots into the build folder (scripts/dashboard_screenshots.sh writes docs/).
find_program(SORTER_CHROMIUM NAMES chromium chromium-browser)
if(TARGET sorterd AND TARGET sorter_python_stubs AND SORTER_CHROMIUM)
  add_test(NAME dashboard_browser
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dashboard_browser_test.py
            --sorterd $<TARGET_FILE:sorterd> --scenarios ${PROJECT_SOURCE_DIR}/scenarios
            --out ${CMAKE_CURRENT_BINARY_DIR}/dashboard_screenshots)
  set_tests_properties(dashboard_browser PROPERTIES LABELS browser TIMEOUT 180
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python:${PROJECT_SOURCE_DIR}/clients/python")
endif()

# The calibration run kinds end to end (a real DEM run of
# scenarios/calibration/small_rotating_drum.json), GetResults and sorterctl's tables.
if(TARGET sorterd AND TARGET sorterctl)
  add_executable(e2e_calibration_tests server_process.cc e2e_calibration_test.cc)
  target_link_libraries(e2e_calibration_tests PRIVATE sorter_worker_lib sorter_proto GTest::gtest_main)
  add_dependencies(e2e_calibration_tests sorterd sorter-worker sorterctl)
  target_compile_definitions(e2e_calibration_tests PRIVATE
    SORTERCTL_PATH="$<TARGET_FILE:sorterctl>"
    SORTERD_PATH="$<TARGET_FILE:sorterd>"
    SORTER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
  gtest_discover_tests(e2e_calibration_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS "e2e;physics" TIMEOUT 300)
endif()

# Auth, tenants, quotas (e2e_auth_test.cc) and TLS (e2e_tls_test.cc, certificates made with
# the openssl CLI at test time) on real processes; together well under a minute.
find_program(SORTER_OPENSSL openssl)
if(TARGET sorterd AND TARGET sorterctl)
  add_executable(e2e_auth_tests server_process.cc e2e_auth_test.cc)
  target_link_libraries(e2e_auth_tests PRIVATE sorter_proto sorter_http_lib GTest::gtest_main)
  add_dependencies(e2e_auth_tests sorterd sorter-worker sorterctl)
  target_compile_definitions(e2e_auth_tests PRIVATE
    SORTERD_PATH="$<TARGET_FILE:sorterd>"
    SORTERCTL_PATH="$<TARGET_FILE:sorterctl>"
    SORTER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
  gtest_discover_tests(e2e_auth_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS e2e TIMEOUT 120)
  # A hostile tenant (e2e_hostile_test.cc): every attack refused at CreateJob, nothing queued.
  add_executable(e2e_hostile_tests server_process.cc e2e_hostile_test.cc)
  target_link_libraries(e2e_hostile_tests PRIVATE sorter_proto GTest::gtest_main gRPC::grpc++)
  target_include_directories(e2e_hostile_tests PRIVATE ${PROJECT_SOURCE_DIR})
  add_dependencies(e2e_hostile_tests sorterd sorter-worker sorterctl)
  target_compile_definitions(e2e_hostile_tests PRIVATE
    SORTERD_PATH="$<TARGET_FILE:sorterd>"
    SORTERCTL_PATH="$<TARGET_FILE:sorterctl>"
    SORTER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
  gtest_discover_tests(e2e_hostile_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS e2e TIMEOUT 120)
  if(SORTER_OPENSSL)
    add_executable(e2e_tls_tests server_process.cc e2e_tls_test.cc)
    target_link_libraries(e2e_tls_tests PRIVATE sorter_proto sorter_rpc_client GTest::gtest_main)
    target_include_directories(e2e_tls_tests PRIVATE ${PROJECT_SOURCE_DIR})
    add_dependencies(e2e_tls_tests sorterd sorter-worker sorterctl)
    target_compile_definitions(e2e_tls_tests PRIVATE
      SORTERD_PATH="$<TARGET_FILE:sorterd>"
      SORTERCTL_PATH="$<TARGET_FILE:sorterctl>"
      OPENSSL_PATH="${SORTER_OPENSSL}"
      SORTER_WORKER_PATH="$<TARGET_FILE:sorter-worker>"
      SORTER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
    gtest_discover_tests(e2e_tls_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS e2e TIMEOUT 120)
  endif()
endif()

# Fault injection on real processes (docs/load-and-faults.md): sorterd killed with SIGKILL
# during a burst of creates; a worker frozen with SIGSTOP past its lease; a results folder
# the server cannot write; result retention by the server itself and its start-up cleanup.
if(TARGET sorterd AND TARGET sorter-worker)
  add_executable(e2e_fault_tests server_process.cc e2e_server_crash_test.cc e2e_lease_fencing_test.cc
                 e2e_results_folder_test.cc e2e_retention_test.cc)
  target_link_libraries(e2e_fault_tests PRIVATE sorter_proto SQLite::SQLite3 GTest::gtest_main)
  add_dependencies(e2e_fault_tests sorterd sorter-worker)
  target_compile_definitions(e2e_fault_tests PRIVATE
    SORTERD_PATH="$<TARGET_FILE:sorterd>"
    SORTER_WORKER_PATH="$<TARGET_FILE:sorter-worker>"
    SORTER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
  gtest_discover_tests(e2e_fault_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS e2e TIMEOUT 300)
endif()

# Checkpoint and resume (docs/checkpoints.md): a worker killed with SIGKILL mid-run, the
# job resumed from its checkpoint on another worker, the result against sorter-sim's
# uninterrupted run bit for bit.
if(TARGET sorterd AND TARGET sorter-worker AND TARGET sorter-sim)
  add_executable(e2e_checkpoint_tests server_process.cc e2e_checkpoint_test.cc)
  target_link_libraries(e2e_checkpoint_tests PRIVATE sorter_proto sorter_result_tables sorter_nozzle_log_file
    sorter_checkpoint_file GTest::gtest_main)
  target_include_directories(e2e_checkpoint_tests PRIVATE ${PROJECT_SOURCE_DIR})
  add_dependencies(e2e_checkpoint_tests sorterd sorter-worker sorter-sim)
  target_compile_definitions(e2e_checkpoint_tests PRIVATE
    SORTERD_PATH="$<TARGET_FILE:sorterd>"
    SORTER_WORKER_PATH="$<TARGET_FILE:sorter-worker>"
    SORTER_SIM_PATH="$<TARGET_FILE:sorter-sim>"
    SORTER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
  gtest_discover_tests(e2e_checkpoint_tests DISCOVERY_TIMEOUT 30 PROPERTIES LABELS e2e TIMEOUT 600)
endif()
# One sorting run with Hertz-Mindlin contacts through sorter-sim, and its step check.
if(TARGET sorter-sim)
  add_test(NAME hertz_sorting_run
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/hertz_sorting_test.py $<TARGET_FILE:sorter-sim>
      ${PROJECT_SOURCE_DIR}/scenarios ${CMAKE_CURRENT_BINARY_DIR}/hertz_sorting)
  set_tests_properties(hertz_sorting_run PROPERTIES LABELS physics TIMEOUT 600)
endif()
# --version on every binary: name, engine version, the checkout's commit.
if(SORTER_WITH_SERVER AND SORTER_WITH_CLIENTS)
  set(SORTER_VERSIONED_BINARIES $<TARGET_FILE:sorterd> $<TARGET_FILE:sorter-worker> $<TARGET_FILE:sorter-sim>
      $<TARGET_FILE:sorterctl> $<TARGET_FILE:sorter-loadgen> $<TARGET_FILE:sorter-clump-library>)
  if(TARGET sorter-field-import)
    list(APPEND SORTER_VERSIONED_BINARIES $<TARGET_FILE:sorter-field-import>)
  endif()
  add_test(NAME binaries_print_version
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/version_test.py ${PROJECT_SOURCE_DIR} ${PROJECT_VERSION}
      ${SORTER_VERSIONED_BINARIES})
endif()

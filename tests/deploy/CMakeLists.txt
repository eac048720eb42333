# Deployment files (docker/) and observability, without a cluster or a network:
#  - deploy_manifests: docker/k8s/*.yaml against the typed models of Debian's
#    python3-kubernetes plus cross-checks, and docker/compose.yaml through Debian's
#    docker-compose (`config -q`); the validator is shown to fail on broken copies.
#  - deploy_e2e: /metrics (text format, promtool when installed) and JSON logs of a real
#    sorterd, and a remote worker over TLS with a worker token from make-dev-secrets.sh.
add_test(NAME deploy_manifests
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/validate_manifests_test.py)
set_tests_properties(deploy_manifests PROPERTIES LABELS deploy TIMEOUT 120
  ENVIRONMENT "SORTER_REPO=${PROJECT_SOURCE_DIR}")
add_test(NAME deploy_validate_repository
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/validate_manifests.py ${PROJECT_SOURCE_DIR}/docker/k8s
          --compose ${PROJECT_SOURCE_DIR}/docker/compose.yaml --require-compose-cli)
set_tests_properties(deploy_validate_repository PROPERTIES LABELS deploy TIMEOUT 120)

if(TARGET sorterd AND TARGET sorter-worker AND TARGET sorter_python_stubs)
  add_test(NAME deploy_e2e COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/deploy_e2e_test.py)
  set_tests_properties(deploy_e2e PROPERTIES LABELS "deploy;e2e" TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python:${PROJECT_SOURCE_DIR}/clients/python;SORTERD=$<TARGET_FILE:sorterd>;SORTER_WORKER=$<TARGET_FILE:sorter-worker>;SORTER_REPO=${PROJECT_SOURCE_DIR}")
endif()

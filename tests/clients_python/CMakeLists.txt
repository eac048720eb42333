add_test(NAME plot_adjustment
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plot_adjustment_test.sh $<TARGET_FILE:sorter-sim> ${PROJECT_SOURCE_DIR})
set_tests_properties(plot_adjustment PROPERTIES TIMEOUT 120)

add_test(NAME plot_transport
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plot_transport_test.sh $<TARGET_FILE:sorter-sim> ${PROJECT_SOURCE_DIR})
set_tests_properties(plot_transport PROPERTIES TIMEOUT 300)

add_test(NAME plot_sorting
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plot_sorting_test.sh $<TARGET_FILE:sorter-sim> ${PROJECT_SOURCE_DIR})
set_tests_properties(plot_sorting PROPERTIES TIMEOUT 120)

add_test(NAME plot_convergence
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plot_convergence_test.sh $<TARGET_FILE:sorter-sim> ${PROJECT_SOURCE_DIR})
set_tests_properties(plot_convergence PROPERTIES TIMEOUT 120)

# The Python client package and the nightly sweep script against a real sorterd
# (clients/python/sorter_client, clients/python/nightly_sweep.py).
if(TARGET sorterd AND TARGET sorter_python_stubs)
  set(_sorter_py_env
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python:${PROJECT_SOURCE_DIR}/clients/python"
    "SORTERD=$<TARGET_FILE:sorterd>"
    "SORTER_SCENARIOS=${PROJECT_SOURCE_DIR}/scenarios"
    "SORTER_CLIENTS=${PROJECT_SOURCE_DIR}/clients/python")
  add_test(NAME python_sorter_client COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/sorter_client_test.py)
  add_test(NAME python_nightly_regression COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/nightly_regression_test.py)
  # Bearer tokens from the Python client (gRPC metadata, HTTP header, $SORTER_TOKEN) and
  # the dashboard (headless Chromium when installed) against sorterd --auth-config.
  add_test(NAME python_auth_client COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/auth_client_test.py)
  set_tests_properties(python_sorter_client python_nightly_regression python_auth_client PROPERTIES TIMEOUT 120
    ENVIRONMENT "${_sorter_py_env}")
endif()

# The package installed with pip into a fresh venv, then the example notebook executed in
# it against a real sorterd (clients/python/pyproject.toml, examples/fig14_sweep.ipynb).
if(TARGET sorterd)
  add_test(NAME python_package_notebook
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/notebook_test.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:sorterd>)
  set_tests_properties(python_package_notebook PROPERTIES TIMEOUT 900)
endif()

# The HTTP API's OpenAPI description: linted (@redocly/cli from tools/lint) and checked
# against a live sorterd (every documented operation answers as described).
add_test(NAME openapi_lint COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/lint_openapi.sh)
if(TARGET sorterd AND TARGET sorter_python_stubs)
  add_test(NAME openapi_live COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/openapi_live_test.py)
  set_tests_properties(openapi_live PROPERTIES TIMEOUT 300
    ENVIRONMENT "${_sorter_py_env};SORTER_OPENAPI=${PROJECT_SOURCE_DIR}/docs/openapi.yaml")
endif()

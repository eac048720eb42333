# The Python client's gRPC stubs (sorter/v1/*_pb2.py, *_pb2_grpc.py), generated from proto/
# by Debian's protoc and grpc_python_plugin into <build>/python, so they always match the
# protos of this build. Use with PYTHONPATH=<build>/python:clients/python.
find_program(SORTER_GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)
set(SORTER_PY_PROTOS dem representatives calibration transport scene sorting convergence scenario job results asset sorter_service worker_service)
set(SORTER_PY_OUT ${CMAKE_BINARY_DIR}/python)
set(_py_outputs "")
set(_py_inputs "")
foreach(name ${SORTER_PY_PROTOS})
  list(APPEND _py_inputs ${PROJECT_SOURCE_DIR}/proto/sorter/v1/${name}.proto)
  list(APPEND _py_outputs ${SORTER_PY_OUT}/sorter/v1/${name}_pb2.py ${SORTER_PY_OUT}/sorter/v1/${name}_pb2_grpc.py)
endforeach()
add_custom_command(OUTPUT ${_py_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${SORTER_PY_OUT}
  COMMAND protobuf::protoc -I ${PROJECT_SOURCE_DIR}/proto --python_out=${SORTER_PY_OUT} --grpc_out=${SORTER_PY_OUT}
          --plugin=protoc-gen-grpc=${SORTER_GRPC_PYTHON_PLUGIN} ${_py_inputs}
  DEPENDS ${_py_inputs}
  COMMENT "Generating the Python gRPC stubs"
  VERBATIM)
add_custom_target(sorter_python_stubs ALL DEPENDS ${_py_outputs})

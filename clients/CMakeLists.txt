add_subdirectory(sorterctl)
# The load generator (clients/loadgen/main.cc; scripts/bench_service.sh).
add_subdirectory(loadgen)
# The Python client package's generated gRPC stubs (clients/python/CMakeLists.txt).
add_subdirectory(python)

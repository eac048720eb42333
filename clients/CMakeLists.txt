add_subdirectory(sorterctl)
# The Python client package's generated gRPC stubs (clients/python/CMakeLists.txt).
add_subdirectory(python)

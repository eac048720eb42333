cmake_minimum_required(VERSION 3.25)
project(sorter VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(SORTER_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(SORTER_WERROR "Treat warnings as errors" ON)
option(SORTER_BUILD_BENCH "Build the benchmarks in bench/" ON)
# Developer switches for building one layer alone; the product needs both.
option(SORTER_WITH_SERVER "Build server/ (sorterd)" ON)
option(SORTER_WITH_CLIENTS "Build clients/ (sorterctl)" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Results must match across worker hosts: no fused multiply-add contraction.
add_compile_options(-ffp-contract=off -Wall -Wextra)
if(SORTER_WERROR)
  add_compile_options(-Werror)
endif()
if(SORTER_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(Protobuf 3.21 REQUIRED)
find_package(gRPC 1.51 CONFIG REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SQLite3 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 CONFIG REQUIRED)
find_package(OpenMP REQUIRED)
find_package(GTest REQUIRED)

# Provenance: the commit the binaries were built from (written into every result file).
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE SORTER_GIT_COMMIT
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT SORTER_GIT_COMMIT)
  set(SORTER_GIT_COMMIT "unknown")
endif()

include(cmake/GrpcProto.cmake)

add_subdirectory(proto)
add_subdirectory(engine)
add_subdirectory(storage)
add_subdirectory(rpc)
add_subdirectory(worker)
if(SORTER_WITH_SERVER)
  add_subdirectory(server)
endif()
if(SORTER_WITH_CLIENTS)
  add_subdirectory(clients)
endif()

enable_testing()
add_subdirectory(tests)
if(SORTER_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
  add_subdirectory(bench)
endif()

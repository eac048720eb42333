# sorter-loadgen: bounded load on a running sorterd (docs/load-and-faults.md): concurrent
# durable CreateJob calls (throughput and latency percentiles) and many WatchJob streams
# on one running job (how late each update arrives). scripts/bench_service.sh drives it.
add_library(sorter_loadgen_lib STATIC load_stats.cc load_channel.cc create_bench.cc watch_bench.cc)
target_include_directories(sorter_loadgen_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_loadgen_lib PUBLIC sorter_proto sorter_rpc_client Threads::Threads)

add_executable(sorter-loadgen main.cc)
target_link_libraries(sorter-loadgen PRIVATE sorter_loadgen_lib sorterctl_lib sorter_build_info CLI11::CLI11)
set_target_properties(sorter-loadgen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

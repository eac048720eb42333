# Client-side channel security shared by sorterctl and sorter-worker (client_channel.h).
add_library(sorter_rpc_client STATIC client_channel.cc)
target_include_directories(sorter_rpc_client PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_rpc_client PUBLIC gRPC::grpc++)

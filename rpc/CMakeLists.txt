# Client-side channel security shared by sorterctl and sorter-worker (client_channel.h).
add_library(sorter_rpc_client STATIC client_channel.cc)
target_include_directories(sorter_rpc_client PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_rpc_client PUBLIC gRPC::grpc++)

# Structured logs (structured_log.h) for sorterd and sorter-worker; no gRPC dependency.
add_library(sorter_structured_log STATIC structured_log.cc)
target_include_directories(sorter_structured_log PUBLIC ${PROJECT_SOURCE_DIR})

# SHA-256 of files (file_digest.h): sorterd announces it for downloads, sorterctl checks it.
find_package(OpenSSL REQUIRED)
add_library(sorter_file_digest STATIC file_digest.cc)
target_include_directories(sorter_file_digest PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sorter_file_digest PUBLIC OpenSSL::Crypto)

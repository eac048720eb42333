# The public API (sorter.v1) and the standard health-check service, compiled once.
grpc_proto_library(sorter_proto
  IMPORT_DIR ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOS sorter/v1/dem.proto sorter/v1/representatives.proto sorter/v1/calibration.proto sorter/v1/convergence.proto sorter/v1/transport.proto sorter/v1/scene.proto sorter/v1/sorting.proto
         sorter/v1/scenario.proto sorter/v1/job.proto sorter/v1/results.proto
         sorter/v1/sorter_service.proto sorter/v1/worker_service.proto sorter/v1/checkpoint_service.proto
         sorter/v1/auth.proto sorter/v1/asset.proto)
# Each generated file includes its imports: build them after protoc wrote all headers.

grpc_proto_library(grpc_health_proto
  IMPORT_DIR /usr/share/grpc-proto
  PROTOS grpc/health/v1/health.proto)

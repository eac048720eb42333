# grpc_proto_library(<target> IMPORT_DIR <dir> PROTOS <rel/path.proto>... [GRPC])
# One protoc call per proto; generated files land in ${CMAKE_CURRENT_BINARY_DIR}/gen with
# include paths that mirror the proto package layout ("sorter/v1/job.pb.h").
function(grpc_proto_library target)
  cmake_parse_arguments(ARG "" "IMPORT_DIR" "PROTOS;DEPENDS" ${ARGN})
  set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen)
  file(MAKE_DIRECTORY ${gen_dir})
  set(sources)
  foreach(proto ${ARG_PROTOS})
    string(REGEX REPLACE "\\.proto$" "" stem ${proto})
    set(outs ${gen_dir}/${stem}.pb.h ${gen_dir}/${stem}.pb.cc
             ${gen_dir}/${stem}.grpc.pb.h ${gen_dir}/${stem}.grpc.pb.cc)
    add_custom_command(
      OUTPUT ${outs}
      COMMAND protobuf::protoc
        --proto_path=${ARG_IMPORT_DIR}
        --cpp_out=${gen_dir} --grpc_out=${gen_dir}
        --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
        ${ARG_IMPORT_DIR}/${proto}
      DEPENDS ${ARG_IMPORT_DIR}/${proto} ${ARG_DEPENDS}
      COMMENT "protoc ${proto}"
      VERBATIM)
    list(APPEND sources ${outs})
  endforeach()
  add_library(${target} STATIC ${sources})
  # Generated code is not ours to keep warning-free.
  target_compile_options(${target} PRIVATE -w)
  target_include_directories(${target} SYSTEM PUBLIC ${gen_dir})
  target_link_libraries(${target} PUBLIC protobuf::libprotobuf gRPC::grpc++)
endfunction()

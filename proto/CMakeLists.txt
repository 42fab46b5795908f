# gaia_proto: the generated gaia.v1 messages and gRPC stubs.
set(GAIA_PROTO_SRC ${CMAKE_CURRENT_SOURCE_DIR}/gaia/v1/avatar.proto)
set(GAIA_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR})
set(GAIA_PROTO_GENERATED
  ${GAIA_PROTO_OUT}/gaia/v1/avatar.pb.cc ${GAIA_PROTO_OUT}/gaia/v1/avatar.pb.h
  ${GAIA_PROTO_OUT}/gaia/v1/avatar.grpc.pb.cc ${GAIA_PROTO_OUT}/gaia/v1/avatar.grpc.pb.h)
add_custom_command(
  OUTPUT ${GAIA_PROTO_GENERATED}
  COMMAND protobuf::protoc
  ARGS --proto_path=${CMAKE_CURRENT_SOURCE_DIR} --cpp_out=${GAIA_PROTO_OUT} --grpc_out=${GAIA_PROTO_OUT}
       --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin> ${GAIA_PROTO_SRC}
  DEPENDS ${GAIA_PROTO_SRC}
  COMMENT "protoc gaia/v1/avatar.proto")
add_library(gaia_proto STATIC ${GAIA_PROTO_GENERATED})
target_include_directories(gaia_proto SYSTEM PUBLIC ${GAIA_PROTO_OUT})
target_link_libraries(gaia_proto PUBLIC gRPC::grpc++ protobuf::libprotobuf)

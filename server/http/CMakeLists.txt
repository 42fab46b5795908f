# gaia_viewer_lib: the browser viewer of gaia-server (--http-port; docs/viewer.md). Boost.Beast
# serves the page, whose assets (web/) are embedded at build time, and one WebSocket per page
# bridged to the AvatarService over gRPC's in-process channel.
find_package(Boost 1.74 REQUIRED)

set(GAIA_VIEWER_PROTO ${CMAKE_CURRENT_SOURCE_DIR}/viewer.proto)
set(GAIA_VIEWER_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/proto)
set(GAIA_VIEWER_PROTO_GENERATED ${GAIA_VIEWER_PROTO_OUT}/viewer.pb.cc ${GAIA_VIEWER_PROTO_OUT}/viewer.pb.h)
add_custom_command(
  OUTPUT ${GAIA_VIEWER_PROTO_GENERATED}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${GAIA_VIEWER_PROTO_OUT}
  COMMAND protobuf::protoc
  ARGS --proto_path=${CMAKE_CURRENT_SOURCE_DIR} --proto_path=${PROJECT_SOURCE_DIR}/proto
       --cpp_out=${GAIA_VIEWER_PROTO_OUT} ${GAIA_VIEWER_PROTO}
  DEPENDS ${GAIA_VIEWER_PROTO}
  COMMENT "protoc server/http/viewer.proto")

file(GLOB GAIA_WEB_ASSETS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/web/*.html ${PROJECT_SOURCE_DIR}/web/*.js
     ${PROJECT_SOURCE_DIR}/web/*.css ${PROJECT_SOURCE_DIR}/web/*.svg)
string(REPLACE ";" "|" GAIA_WEB_ASSET_LIST "${GAIA_WEB_ASSETS}")
set(GAIA_WEB_ASSETS_CC ${CMAKE_CURRENT_BINARY_DIR}/web_assets_data.cc)
add_custom_command(
  OUTPUT ${GAIA_WEB_ASSETS_CC}
  COMMAND ${CMAKE_COMMAND} -DFILES=${GAIA_WEB_ASSET_LIST} -DOUT=${GAIA_WEB_ASSETS_CC}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_web_assets.cmake
  DEPENDS ${GAIA_WEB_ASSETS} ${CMAKE_CURRENT_SOURCE_DIR}/embed_web_assets.cmake
  COMMENT "embed web/ into gaia-server"
  VERBATIM)

file(GLOB GAIA_VIEWER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(gaia_viewer_lib STATIC ${GAIA_VIEWER_SOURCES} ${GAIA_VIEWER_PROTO_GENERATED} ${GAIA_WEB_ASSETS_CC})
target_include_directories(gaia_viewer_lib PUBLIC ${PROJECT_SOURCE_DIR} ${GAIA_VIEWER_PROTO_OUT})
target_link_libraries(gaia_viewer_lib PUBLIC gaia_server_lib gaia_common Boost::headers Threads::Threads
                      PRIVATE gaia_warnings)

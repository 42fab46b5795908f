# gaia_common: what gaia-server, gaia-client and gaia-tool all use — the dashed command-line
# flags, channel credentials, the demo track, FlameParams ⇄ gaia.v1.FlameFrame.
file(GLOB GAIA_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(gaia_common STATIC ${GAIA_COMMON_SOURCES})
target_include_directories(gaia_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gaia_common PUBLIC gaia_head gaia_proto gRPC::grpc++ PRIVATE gaia_warnings)

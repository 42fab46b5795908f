# gaia-server: the gRPC service over core/ (server/*.cc; server_main.cc is the binary).
find_package(OpenSSL REQUIRED)
find_package(prometheus-cpp CONFIG REQUIRED)
file(GLOB GAIA_SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM GAIA_SERVER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/server_main.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/health_check_main.cc ${CMAKE_CURRENT_SOURCE_DIR}/health_probe.cc)
add_library(gaia_server_lib STATIC ${GAIA_SERVER_SOURCES})
target_include_directories(gaia_server_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gaia_server_lib PUBLIC gaia_core gaia_common gaia_proto OpenSSL::Crypto prometheus-cpp::pull
                      PRIVATE gaia_warnings)

add_executable(gaia-server server_main.cc)
add_subdirectory(http)
target_link_libraries(gaia-server PRIVATE gaia_server_lib gaia_viewer_lib gRPC::grpc++_reflection absl::flags absl::flags_parse
                      absl::flags_usage gaia_warnings)

# gaia-healthcheck: a small probe without the avatar pipeline (Docker HEALTHCHECK, compose, tests).
add_library(gaia_health_probe STATIC health_probe.cc)
target_include_directories(gaia_health_probe PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gaia_health_probe PUBLIC gRPC::grpc++ PRIVATE gaia_common gaia_warnings)
add_executable(gaia-healthcheck health_check_main.cc)
target_link_libraries(gaia-healthcheck PRIVATE gaia_health_probe gaia_warnings)

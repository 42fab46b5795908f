# gaia-client: the command-line client of the AvatarService (docs/client.md). Its logic is the
# library gaia_client_lib, which the unit tests link (tests/client/).
# It links of core/ only what it uses: the FLAME frame (head/), files (io/), the Gaussian buffer
# decoders (encode/), RIG's animator and the renderer for `replay --render-local` (rig/) and, for
# `track`, the photo fit (photo/: face-api's nets and the landmark fit).
file(GLOB GAIA_CLIENT_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM GAIA_CLIENT_LIB_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
add_library(gaia_client_lib STATIC ${GAIA_CLIENT_LIB_SOURCES})
target_include_directories(gaia_client_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gaia_client_lib
  PUBLIC gaia_common gaia_head gaia_encode gaia_rig gaia_photo gaia_proto absl::status absl::statusor absl::strings absl::str_format
         Threads::Threads
  PRIVATE PkgConfig::OIIO nlohmann_json::nlohmann_json gaia_warnings)

add_executable(gaia-client main.cc)
target_link_libraries(gaia-client PRIVATE gaia_client_lib gaia_warnings)

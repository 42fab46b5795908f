# gaia-tool: offline commands over core/ (mesh export, previews, renders).
file(GLOB GAIA_TOOL_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM GAIA_TOOL_LIB_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/gaia_tool_main.cc)
add_library(gaia_tool_lib STATIC ${GAIA_TOOL_LIB_SOURCES})
target_include_directories(gaia_tool_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gaia_tool_lib PUBLIC gaia_core PkgConfig::OIIO PRIVATE gaia_warnings)

add_executable(gaia-tool gaia_tool_main.cc)
target_link_libraries(gaia-tool PRIVATE gaia_tool_lib absl::flags absl::flags_parse absl::flags_usage
                      gaia_warnings)

# gaia_core: everything numeric; no transport code.
file(GLOB_RECURSE GAIA_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(gaia_core STATIC ${GAIA_CORE_SOURCES})
target_include_directories(gaia_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gaia_core
  PUBLIC Eigen3::Eigen absl::status absl::statusor absl::strings absl::str_format
         nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE PkgConfig::LIBZIP PkgConfig::OIIO ZLIB::ZLIB gaia_warnings gaia_arch)
target_compile_options(gaia_core PUBLIC ${GAIA_ARCH_FLAGS})
# oneDNN (libdnnl-dev) runs the neural generator's convolutions; Debian ships no CMake config.
find_path(DNNL_INCLUDE_DIR dnnl.hpp REQUIRED)
find_library(DNNL_LIBRARY dnnl REQUIRED)
target_include_directories(gaia_core SYSTEM PRIVATE ${DNNL_INCLUDE_DIR})
target_link_libraries(gaia_core PRIVATE ${DNNL_LIBRARY})
# core/face sets the OpenMP thread count of its oneDNN calls (libdnnl's own runtime, libgomp).
target_link_libraries(gaia_core PRIVATE gomp)
# core/face matches tfjs' float32 arithmetic op by op: no multiply-add contraction there.
file(GLOB GAIA_FACE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/face/*.cc)
set_source_files_properties(${GAIA_FACE_SOURCES} PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# core/photo fits the head to a photo's landmarks by robust least squares (libceres-dev).
find_package(Ceres REQUIRED)
target_link_libraries(gaia_core PRIVATE Ceres::ceres)

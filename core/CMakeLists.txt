# gaia_core: everything numeric, no transport code — one static library per folder, each linking
# only the folders below it (docs/architecture.md), so that a program links what it uses;
# gaia_core is all of them.
function(gaia_core_library folder)
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cc)
  add_library(gaia_${folder} STATIC ${sources})
  # A file with its own code-generation pragmas (a target ISA, no FMA contraction for a
  # reference path) compiles alone: in a unity source they would reach the files after it.
  foreach(source IN LISTS sources)
    file(STRINGS ${source} pragmas REGEX "^#pragma (GCC|STDC|clang) ")
    if(pragmas)
      set_source_files_properties(${source} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
    endif()
  endforeach()
  target_include_directories(gaia_${folder} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(gaia_${folder} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE} gaia_warnings gaia_arch)
  target_compile_options(gaia_${folder} PUBLIC ${GAIA_ARCH_FLAGS})
endfunction()

gaia_core_library(util DEPS Eigen3::Eigen absl::status absl::statusor absl::strings absl::str_format
                            Threads::Threads)
gaia_core_library(render DEPS gaia_util)
gaia_core_library(io DEPS gaia_render nlohmann_json::nlohmann_json PRIVATE PkgConfig::LIBZIP ZLIB::ZLIB PkgConfig::OIIO)
gaia_core_library(encode DEPS gaia_render PRIVATE PkgConfig::OIIO ZLIB::ZLIB PkgConfig::ZSTD)
gaia_core_library(head DEPS gaia_io)
gaia_core_library(uv DEPS gaia_head)
gaia_core_library(attributes DEPS gaia_uv)
gaia_core_library(generator DEPS gaia_attributes)
gaia_core_library(avatar DEPS gaia_generator)
gaia_core_library(rig DEPS gaia_avatar gaia_encode)
# oneDNN (libdnnl-dev) runs the neural generator's convolutions; Debian ships no CMake config.
find_path(DNNL_INCLUDE_DIR dnnl.hpp REQUIRED)
find_library(DNNL_LIBRARY dnnl REQUIRED)
target_include_directories(gaia_generator SYSTEM PRIVATE ${DNNL_INCLUDE_DIR})
target_link_libraries(gaia_generator PRIVATE ${DNNL_LIBRARY})

# core/face: face-api's nets (oneDNN fast path; it sets the OpenMP thread count of its calls,
# libdnnl's own runtime libgomp) and tfjs' float32 arithmetic op by op: no multiply-add contraction.
gaia_core_library(face DEPS gaia_io PRIVATE ${DNNL_LIBRARY} gomp)
target_include_directories(gaia_face SYSTEM PRIVATE ${DNNL_INCLUDE_DIR})
target_compile_options(gaia_face PRIVATE -ffp-contract=off)
# core/photo fits the head to a photo's landmarks by robust least squares (libceres-dev).
find_package(Ceres REQUIRED)
gaia_core_library(photo DEPS gaia_avatar gaia_face PRIVATE Ceres::ceres)

add_library(gaia_core INTERFACE)
target_link_libraries(gaia_core INTERFACE gaia_avatar gaia_encode gaia_rig gaia_photo)

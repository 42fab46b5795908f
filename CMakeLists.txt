cmake_minimum_required(VERSION 3.25)
project(gaia VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# AVX2 + FMA + F16C baseline; wider ISAs are dispatched at run time where they pay.
set(GAIA_ARCH_FLAGS -mavx2 -mfma -mf16c -mbmi2)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O3 -g -DNDEBUG")

option(GAIA_BUILD_TESTS "Build the GoogleTest suites" ON)
option(GAIA_BUILD_BENCH "Build the Google Benchmark suites" ON)
option(GAIA_BUILD_FUZZ "Build the libFuzzer targets (clang; the fuzz preset)" OFF)
# The sanitizer presets (debug, tsan) compile each core library as a few unity sources: CI builds
# them from scratch, and most of a file's compile time is the headers it shares with its
# neighbours. Names in anonymous namespaces must therefore be unique within a library. Release
# builds compile core file by file (its floats, which identity ids pin, depend on inlining).
option(GAIA_UNITY_LIBRARIES "Unity-build core's libraries (the programs' always are; not fuzz, bench)" OFF)
# The test files, eight to a unity source in every preset (tests/CMakeLists.txt): two thirds of
# a test file's compile time is headers and gtest/gRPC code its neighbours compile too. Turn it
# off for a quicker edit-compile loop on one test file.
option(GAIA_UNITY_TESTS "Unity-build gaia_tests" ON)

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(absl REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
# Debian's OpenImageIO CMake config points at missing files; pkg-config is reliable.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
# zstd (libzstd-dev): the entropy coder of GAUSSIANS_Q (core/encode/gaussian_quantized.h).
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(Protobuf REQUIRED)
# gRPC's config import-checks the protoc plugins of protobuf-compiler-grpc (installed beside it).
find_package(gRPC CONFIG REQUIRED)
find_package(ZLIB REQUIRED)

# Warnings apply to our targets only (not to third-party headers, included as SYSTEM).
add_library(gaia_warnings INTERFACE)
target_compile_options(gaia_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror=return-type)
add_library(gaia_arch INTERFACE)
target_compile_options(gaia_arch INTERFACE ${GAIA_ARCH_FLAGS})

set(CMAKE_UNITY_BUILD ${GAIA_UNITY_LIBRARIES})
add_subdirectory(core)
# The programs' own code (transport, flags, files, previews) pins no identity's floats: unity
# sources in every preset (most of a server or client file's compile time is gRPC's headers).
set(CMAKE_UNITY_BUILD ON)
add_subdirectory(proto)
add_subdirectory(common)
add_subdirectory(tools)
add_subdirectory(server)
add_subdirectory(client)
# Fuzz and benchmark files share helper names in their anonymous namespaces.
set(CMAKE_UNITY_BUILD OFF)

if(GAIA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(GAIA_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
if(GAIA_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

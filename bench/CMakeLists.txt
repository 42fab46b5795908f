file(GLOB GAIA_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
add_executable(gaia_bench ${GAIA_BENCH_SOURCES})
target_link_libraries(gaia_bench PRIVATE gaia_core gaia_common benchmark::benchmark benchmark::benchmark_main
                      gaia_warnings)

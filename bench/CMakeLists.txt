file(GLOB GAIA_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
# The renderer's benchmark scenes are test fixtures (tests/render/test_scenes.h), outside gaia_core.
add_executable(gaia_bench ${GAIA_BENCH_SOURCES} ${PROJECT_SOURCE_DIR}/tests/render/test_scenes.cc)
target_link_libraries(gaia_bench PRIVATE gaia_core gaia_common benchmark::benchmark benchmark::benchmark_main
                      gaia_warnings)

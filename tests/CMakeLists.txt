# One GoogleTest binary for all unit, golden and loader tests; ctest sees each test case. The
# folders mirror the sources' (core/, common/, server/, client/, tools/). Beside the tests: the
# renderer's synthetic scenes (fixtures, also used by bench/) and the counting operator new.
file(GLOB_RECURSE GAIA_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
add_executable(gaia_tests ${GAIA_TEST_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/render/test_scenes.cc
               ${CMAKE_CURRENT_SOURCE_DIR}/allocation_counter.cc)
target_include_directories(gaia_tests PRIVATE ${PROJECT_SOURCE_DIR})
# A test file keeps its helpers in `namespace GAIA_TEST_FILE`: a name unique to the file in a
# unity build (eight files share a translation unit), empty (an anonymous namespace) otherwise.
# The scenes and the counting operator new are shared by every file and compile alone.
set_target_properties(gaia_tests PROPERTIES UNITY_BUILD ${GAIA_UNITY_TESTS} UNITY_BUILD_UNIQUE_ID GAIA_TEST_FILE)
if(NOT GAIA_UNITY_TESTS)
  target_compile_definitions(gaia_tests PRIVATE GAIA_TEST_FILE=)
endif()
set_source_files_properties(render/test_scenes.cc allocation_counter.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# Under ASan (debug preset) the test code itself compiles at -O0, a third faster than -O1; the
# code under test keeps the preset's -O1.
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  target_compile_options(gaia_tests PRIVATE -O0)
endif()
target_link_libraries(gaia_tests PRIVATE gaia_core gaia_common gaia_tool_lib GTest::gtest GTest::gtest_main
                      GTest::gmock gaia_warnings)
target_compile_definitions(gaia_tests PRIVATE
  GAIA_PYTHON="/usr/bin/python3"
  GAIA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GAIA_TEST_TMPDIR="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  GAIA_TOOL_BINARY="$<TARGET_FILE:gaia-tool>")
add_dependencies(gaia_tests gaia-tool)
include(GoogleTest)
gtest_discover_tests(gaia_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
# Integration tests talk to the real gaia-server over loopback.
target_link_libraries(gaia_tests PRIVATE gaia_server_lib gaia_proto gRPC::grpc++)
target_compile_definitions(gaia_tests PRIVATE GAIA_SERVER_BINARY="$<TARGET_FILE:gaia-server>")
add_dependencies(gaia_tests gaia-server)
target_link_libraries(gaia_tests PRIVATE $<TARGET_NAME_IF_EXISTS:gaia_client_lib>)
target_compile_definitions(gaia_tests PRIVATE GAIA_CLIENT_BINARY="$<TARGET_FILE:gaia-client>")
add_dependencies(gaia_tests gaia-client)
target_compile_definitions(gaia_tests PRIVATE GAIA_HEALTHCHECK_BINARY="$<TARGET_FILE:gaia-healthcheck>")
add_dependencies(gaia_tests gaia-healthcheck)
# The face-analysis judge of ./gaia eval (eval/, Node with face-api's nets): the judge on real
# photos and non-faces, its determinism, and a jaw sweep of the current avatar (label eval).
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  set(GAIA_EVAL_TIMEOUT 120)
else()
  set(GAIA_EVAL_TIMEOUT 600)  # sanitizer builds render several times slower
endif()
add_test(NAME EvalJudge
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/eval/judge_test.sh $<TARGET_FILE:gaia-tool>
                 ${CMAKE_CURRENT_BINARY_DIR}/tmp/EvalJudge)
set_tests_properties(EvalJudge PROPERTIES LABELS eval TIMEOUT ${GAIA_EVAL_TIMEOUT})

include(GoogleTest)

set(KINFRAME_TEST_TEMP "${CMAKE_BINARY_DIR}/Testing/Temporary")
set(KINFRAME_BASELINES "${CMAKE_CURRENT_SOURCE_DIR}/baselines")
set(KINFRAME_FIXTURES "${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
# Tests keep the prepared-trial cache in the build folder, never beside a committed session.
set(KINFRAME_TEST_ENV "KINFRAME_CACHE_DIR=${KINFRAME_TEST_TEMP}/cache")

# Core never includes Qt or VTK (STYLE.md, One-way layers).
add_test(NAME core_includes_no_qt_or_vtk
         COMMAND ${CMAKE_COMMAND} -DCORE_DIR=${CMAKE_SOURCE_DIR}/core
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_core_includes.cmake)
set_tests_properties(core_includes_no_qt_or_vtk PROPERTIES LABELS core)

# The simulator's truth is a second implementation: its objects call no judged function.
find_program(KINFRAME_NM NAMES nm REQUIRED)
add_test(NAME simulator_truth_is_independent
         COMMAND ${CMAKE_COMMAND} -DNM=${KINFRAME_NM} -DCORE_LIB=$<TARGET_FILE:kinframe_core>
                 -DSIM_DIR=${CMAKE_SOURCE_DIR}/core/src/sim
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_simulator_independent.cmake)
set_tests_properties(simulator_truth_is_independent PROPERTIES LABELS core)

# Every C++ file stays formatted by the committed .clang-format (STYLE.md).
find_program(KINFRAME_CLANG_FORMAT NAMES clang-format clang-format-14)
if(KINFRAME_CLANG_FORMAT)
  add_test(NAME source_formatted
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                   -DCLANG_FORMAT=${KINFRAME_CLANG_FORMAT}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_format.cmake)
  set_tests_properties(source_formatted PROPERTIES LABELS core)
endif()

# Unit tests of core.
file(GLOB KINFRAME_UNIT_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp")
add_executable(test_core ${KINFRAME_UNIT_SOURCES})
target_link_libraries(test_core PRIVATE kinframe_core GTest::gtest_main kinframe_warnings
                      nlohmann_json::nlohmann_json ZLIB::ZLIB)
target_compile_definitions(test_core PRIVATE
  KINFRAME_FIXTURES_DIR="${KINFRAME_FIXTURES}"
  KINFRAME_TEST_TEMP="${KINFRAME_TEST_TEMP}"
  KINFRAME_REAL_SAMPLES_DIR="${KINFRAME_REAL_SAMPLES_DIR}"
  KINFRAME_FUZZ_REGRESSIONS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions")
target_include_directories(test_core PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/fuzz")
gtest_discover_tests(test_core PROPERTIES ENVIRONMENT "${KINFRAME_TEST_ENV}" LABELS core DISCOVERY_TIMEOUT 60)

# End-to-end pipeline tests against the simulator's ground truth.
add_executable(test_pipeline integration/test_pipeline.cpp integration/test_pipeline_paths.cpp
               integration/test_real_recording.cpp integration/test_trackers_pipeline.cpp
               integration/test_learned.cpp integration/test_merge.cpp)
target_link_libraries(test_pipeline PRIVATE kinframe_core GTest::gtest_main kinframe_warnings)
# The preparation steps' own header (streams.h), for the test of preparing one Kinect joint.
target_include_directories(test_pipeline PRIVATE "${CMAKE_SOURCE_DIR}/core/src/pipeline")
target_compile_definitions(test_pipeline PRIVATE
  KINFRAME_TEST_TEMP="${KINFRAME_TEST_TEMP}"
  KINFRAME_REAL_SAMPLES_DIR="${KINFRAME_REAL_SAMPLES_DIR}"
  KINFRAME_SAMPLE_SESSIONS_DIR="${CMAKE_SOURCE_DIR}/sample_sessions")
gtest_discover_tests(test_pipeline PROPERTIES ENVIRONMENT "${KINFRAME_TEST_ENV}" LABELS "core;integration" DISCOVERY_TIMEOUT 60 TIMEOUT 900)

# kinframe-cli's commands without a display (also built by the asan preset, without the GUI).
add_executable(test_cli_commands cli/test_cli_commands.cpp cli/test_cli_init.cpp
                                 cli/test_cli_uiprmd.cpp)
target_link_libraries(test_cli_commands PRIVATE kinframe_core GTest::gtest_main kinframe_warnings
                      nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli_commands PRIVATE
  KINFRAME_TEST_TEMP="${KINFRAME_TEST_TEMP}"
  KINFRAME_CLI_EXE="$<TARGET_FILE:kinframe-cli>"
  KINFRAME_FIXTURES_DIR="${KINFRAME_FIXTURES}"
  KINFRAME_REAL_SAMPLES_DIR="${KINFRAME_REAL_SAMPLES_DIR}"
  KINFRAME_FUZZ_REGRESSIONS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions"
  KINFRAME_SAMPLE_SESSIONS_DIR="${CMAKE_SOURCE_DIR}/sample_sessions")
if(KINFRAME_USE_JEMALLOC)
  target_compile_definitions(test_cli_commands PRIVATE KINFRAME_WITH_JEMALLOC)
endif()
add_dependencies(test_cli_commands kinframe-cli)
gtest_discover_tests(test_cli_commands PROPERTIES ENVIRONMENT "${KINFRAME_TEST_ENV}" LABELS cli DISCOVERY_TIMEOUT 60 TIMEOUT 900)

if(KINFRAME_BUILD_GUI)
  add_library(kinframe_snapshot STATIC snapshot/snapshot.cpp)
  target_include_directories(kinframe_snapshot PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/snapshot")
  target_link_libraries(kinframe_snapshot PUBLIC opencv_core opencv_imgproc opencv_imgcodecs
                        PRIVATE kinframe_warnings)

  set(KINFRAME_SNAPSHOT_DEFS
    KINFRAME_BASELINES_DIR="${KINFRAME_BASELINES}"
    KINFRAME_TEST_TEMP="${KINFRAME_TEST_TEMP}"
    KINFRAME_GUI_EXE="$<TARGET_FILE:kinframe>"
    KINFRAME_CLI_EXE="$<TARGET_FILE:kinframe-cli>")

  add_executable(test_render snapshot/test_render.cpp)
  target_link_libraries(test_render PRIVATE kinframe_scene kinframe_snapshot GTest::gtest_main
                        kinframe_warnings)
  target_compile_definitions(test_render PRIVATE ${KINFRAME_SNAPSHOT_DEFS})
  gtest_discover_tests(test_render PROPERTIES ENVIRONMENT "${KINFRAME_TEST_ENV}" LABELS render DISCOVERY_TIMEOUT 60)

  add_executable(test_snapshot_selfcheck snapshot/test_snapshot_selfcheck.cpp)
  target_link_libraries(test_snapshot_selfcheck PRIVATE kinframe_snapshot GTest::gtest_main
                        kinframe_warnings)
  target_compile_definitions(test_snapshot_selfcheck PRIVATE ${KINFRAME_SNAPSHOT_DEFS})
  gtest_discover_tests(test_snapshot_selfcheck PROPERTIES ENVIRONMENT "${KINFRAME_TEST_ENV}" LABELS render DISCOVERY_TIMEOUT 60)

  add_executable(test_window snapshot/test_window.cpp)
  target_link_libraries(test_window PRIVATE kinframe_snapshot GTest::gtest_main kinframe_warnings)
  target_compile_definitions(test_window PRIVATE ${KINFRAME_SNAPSHOT_DEFS})
  add_dependencies(test_window kinframe)
  gtest_discover_tests(test_window PROPERTIES ENVIRONMENT "${KINFRAME_TEST_ENV}" LABELS widgets DISCOVERY_TIMEOUT 60)

  set(CMAKE_AUTOMOC ON)
  find_package(Qt6 REQUIRED COMPONENTS Test)
  add_executable(test_report snapshot/test_report.cpp)
  target_link_libraries(test_report PRIVATE kinframe_app kinframe_snapshot Qt6::Test GTest::gtest
                        kinframe_warnings)
  target_compile_definitions(test_report PRIVATE ${KINFRAME_SNAPSHOT_DEFS}
    KINFRAME_SAMPLE_SESSIONS_DIR="${CMAKE_SOURCE_DIR}/sample_sessions"
    KINFRAME_REAL_SAMPLES_DIR="${KINFRAME_REAL_SAMPLES_DIR}")
  target_include_directories(test_report PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/integration"
                             "${CMAKE_CURRENT_SOURCE_DIR}/unit")
  add_dependencies(test_report kinframe-cli)
  gtest_discover_tests(test_report PROPERTIES ENVIRONMENT "${KINFRAME_TEST_ENV}" LABELS widgets DISCOVERY_TIMEOUT 60 TIMEOUT 600)

  add_executable(test_gui snapshot/test_gui.cpp)
  target_link_libraries(test_gui PRIVATE kinframe_app kinframe_snapshot Qt6::Test GTest::gtest kinframe_warnings)
  target_compile_definitions(test_gui PRIVATE ${KINFRAME_SNAPSHOT_DEFS}
    KINFRAME_SAMPLE_SESSIONS_DIR="${CMAKE_SOURCE_DIR}/sample_sessions"
    KINFRAME_REAL_SAMPLES_DIR="${KINFRAME_REAL_SAMPLES_DIR}")
  target_include_directories(test_gui PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/integration")
  gtest_discover_tests(test_gui PROPERTIES ENVIRONMENT "${KINFRAME_TEST_ENV}" LABELS widgets DISCOVERY_TIMEOUT 60 TIMEOUT 600)

  add_executable(test_controller snapshot/test_controller.cpp)
  target_link_libraries(test_controller PRIVATE kinframe_app Qt6::Test GTest::gtest kinframe_warnings)
  target_compile_definitions(test_controller PRIVATE ${KINFRAME_SNAPSHOT_DEFS}
    KINFRAME_SAMPLE_SESSIONS_DIR="${CMAKE_SOURCE_DIR}/sample_sessions")
  gtest_discover_tests(test_controller PROPERTIES ENVIRONMENT "${KINFRAME_TEST_ENV}" LABELS widgets DISCOVERY_TIMEOUT 60 TIMEOUT 600)

  add_executable(test_autosave_kill snapshot/test_autosave_kill.cpp)
  target_link_libraries(test_autosave_kill PRIVATE kinframe_core GTest::gtest_main kinframe_warnings)
  target_compile_definitions(test_autosave_kill PRIVATE KINFRAME_TEST_TEMP="${KINFRAME_TEST_TEMP}")
  gtest_discover_tests(test_autosave_kill PROPERTIES ENVIRONMENT "${KINFRAME_TEST_ENV}" LABELS widgets DISCOVERY_TIMEOUT 60)

  add_executable(test_cli cli/test_cli.cpp)
  target_link_libraries(test_cli PRIVATE kinframe_core kinframe_snapshot GTest::gtest_main kinframe_warnings)
  target_compile_definitions(test_cli PRIVATE ${KINFRAME_SNAPSHOT_DEFS}
    KINFRAME_SAMPLE_SESSIONS_DIR="${CMAKE_SOURCE_DIR}/sample_sessions"
    KINFRAME_REAL_SAMPLES_DIR="${KINFRAME_REAL_SAMPLES_DIR}")
  add_dependencies(test_cli kinframe-cli)
  gtest_discover_tests(test_cli PROPERTIES ENVIRONMENT "${KINFRAME_TEST_ENV}" LABELS cli DISCOVERY_TIMEOUT 60)
endif()

if(KINFRAME_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

find_package(benchmark REQUIRED)
file(GLOB KINFRAME_BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
foreach(src IN LISTS KINFRAME_BENCH_SOURCES)
  get_filename_component(name "${src}" NAME_WE)
  add_executable(${name} "${src}")
  target_link_libraries(${name} PRIVATE kinframe_core benchmark::benchmark TBB::tbb)
endforeach()
# The signal step is timed on the pipeline's own (internal) stream preparation.
target_include_directories(bench_signal PRIVATE "${CMAKE_SOURCE_DIR}/core/src/pipeline")
target_compile_definitions(bench_signal PRIVATE
  KINFRAME_SAMPLE_SESSIONS_DIR="${CMAKE_SOURCE_DIR}/sample_sessions")
target_compile_definitions(bench_io PRIVATE
  KINFRAME_SAMPLE_SESSIONS_DIR="${CMAKE_SOURCE_DIR}/sample_sessions")

# kill -9 during autosave (a program that prints a count, run by scripts/bench.sh).
add_executable(autosave_kill autosave_kill.cpp)
target_link_libraries(autosave_kill PRIVATE kinframe_core)

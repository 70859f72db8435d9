# kinframe_core: all processing. Eigen, TBB, nlohmann_json, zlib and xgboost only; never Qt or VTK.
file(GLOB_RECURSE KINFRAME_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")

configure_file(include/kinframe/version.h.in
               "${CMAKE_CURRENT_BINARY_DIR}/include/kinframe/version.h" @ONLY)

# kBuildId (kinframe/build_id.h): a hash of core's sources and headers, computed again whenever
# one changes; the prepared-trial cache is keyed on it.
file(GLOB_RECURSE KINFRAME_CORE_HEADERS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/include/*.h"
     "${CMAKE_CURRENT_SOURCE_DIR}/src/*.h")
set(KINFRAME_BUILD_ID_HEADER "${CMAKE_CURRENT_BINARY_DIR}/include/kinframe/build_id.h")
add_custom_command(
  OUTPUT "${KINFRAME_BUILD_ID_HEADER}"
  COMMAND "${CMAKE_COMMAND}" "-DOUT=${KINFRAME_BUILD_ID_HEADER}"
          "-DROOT=${CMAKE_CURRENT_SOURCE_DIR}" -P "${CMAKE_CURRENT_SOURCE_DIR}/build_id.cmake"
  DEPENDS ${KINFRAME_CORE_SOURCES} ${KINFRAME_CORE_HEADERS}
          "${CMAKE_CURRENT_SOURCE_DIR}/include/kinframe/version.h.in"
          "${CMAKE_CURRENT_SOURCE_DIR}/build_id.cmake"
  COMMENT "Hashing core's sources (the prepared-trial cache's build identity)"
  VERBATIM)

add_library(kinframe_core STATIC ${KINFRAME_CORE_SOURCES} "${KINFRAME_BUILD_ID_HEADER}")
target_include_directories(kinframe_core PUBLIC
  "${CMAKE_CURRENT_SOURCE_DIR}/include"
  "${CMAKE_CURRENT_BINARY_DIR}/include")
target_link_libraries(kinframe_core
  PUBLIC Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json TBB::tbb ZLIB::ZLIB kinframe_xgboost kinframe_warnings)
target_compile_definitions(kinframe_core PUBLIC
  KINFRAME_RESOURCES_DIR="${KINFRAME_RESOURCES_DIR}")
set_target_properties(kinframe_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

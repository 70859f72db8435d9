# kinframe_core: all processing. Eigen, TBB and nlohmann_json only; never Qt or VTK.
file(GLOB_RECURSE KINFRAME_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")

configure_file(include/kinframe/version.h.in
               "${CMAKE_CURRENT_BINARY_DIR}/include/kinframe/version.h" @ONLY)

add_library(kinframe_core STATIC ${KINFRAME_CORE_SOURCES})
target_include_directories(kinframe_core PUBLIC
  "${CMAKE_CURRENT_SOURCE_DIR}/include"
  "${CMAKE_CURRENT_BINARY_DIR}/include")
target_link_libraries(kinframe_core
  PUBLIC Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json TBB::tbb kinframe_warnings)
target_compile_definitions(kinframe_core PUBLIC
  KINFRAME_RESOURCES_DIR="${KINFRAME_RESOURCES_DIR}")
set_target_properties(kinframe_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

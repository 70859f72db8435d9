cmake_minimum_required(VERSION 3.25)
# Debian's VTK config needs the C language enabled (its MPI target fails otherwise).
project(kinframe VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(KINFRAME_WERROR "Treat warnings as errors" OFF)
option(KINFRAME_BUILD_TESTS "Build the tests" ON)
option(KINFRAME_BUILD_GUI "Build the Qt GUI and the VTK scene" ON)
option(KINFRAME_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(KINFRAME_BUILD_FUZZERS "Build the libFuzzer targets (clang)" OFF)
# The executables allocate with jemalloc on transparent huge pages (app/allocator.cpp): a
# cohort's prepared trials and angle series are a gigabyte of small blocks, and on 4 KiB pages
# their first touch costs more than reading them. Not with sanitizers, which bring their own.
option(KINFRAME_USE_JEMALLOC "Link the executables with jemalloc" ON)
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize" OR KINFRAME_BUILD_FUZZERS)
  set(KINFRAME_USE_JEMALLOC OFF)
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

add_library(kinframe_warnings INTERFACE)
target_compile_options(kinframe_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(KINFRAME_WERROR)
  target_compile_options(kinframe_warnings INTERFACE -Werror)
endif()

set(KINFRAME_RESOURCES_DIR "${CMAKE_CURRENT_SOURCE_DIR}/resources")
set(KINFRAME_REAL_SAMPLES_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/real_samples"
    CACHE PATH "Folder of real device recordings used by reader tests (skipped when absent)")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(ZLIB REQUIRED)
# LM, the learned method: xgboost's C API (libxgboost-dev). Its CMake package in Debian 12 names
# the xgboost command-line tool, which the library package does not install: found directly.
find_library(KINFRAME_XGBOOST_LIBRARY xgboost REQUIRED)
find_path(KINFRAME_XGBOOST_INCLUDE_DIR xgboost/c_api.h REQUIRED)
add_library(kinframe_xgboost INTERFACE)
target_link_libraries(kinframe_xgboost INTERFACE "${KINFRAME_XGBOOST_LIBRARY}")
target_include_directories(kinframe_xgboost SYSTEM INTERFACE "${KINFRAME_XGBOOST_INCLUDE_DIR}")
if(KINFRAME_USE_JEMALLOC)
  find_library(KINFRAME_JEMALLOC_LIBRARY NAMES jemalloc)
  find_path(KINFRAME_JEMALLOC_INCLUDE_DIR NAMES jemalloc/jemalloc.h)
  if(NOT KINFRAME_JEMALLOC_LIBRARY OR NOT KINFRAME_JEMALLOC_INCLUDE_DIR)
    message(FATAL_ERROR "jemalloc not found: run scripts/install-deps.sh (Debian package "
                        "libjemalloc-dev), or configure with -DKINFRAME_USE_JEMALLOC=OFF")
  endif()
endif()

add_subdirectory(core)

if(KINFRAME_BUILD_GUI)
  find_package(Qt6 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets Charts Svg)
  find_package(VTK REQUIRED COMPONENTS
    CommonCore CommonDataModel CommonColor CommonTransforms
    FiltersSources FiltersCore FiltersGeneral
    RenderingCore RenderingOpenGL2 RenderingAnnotation RenderingFreeType
    InteractionStyle IOImage)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
  add_subdirectory(widgets)
endif()

if(KINFRAME_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

find_package(CLI11 REQUIRED)
add_subdirectory(app)

if(KINFRAME_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

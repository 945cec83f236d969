cmake_minimum_required(VERSION 3.25)
project(l1spline VERSION 0.1.0 LANGUAGES C)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(L1sCompilerFlags)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(L1S_BUILD_TESTS "Build the cmocka test suite" ON)
option(L1S_BUILD_BENCH "Build the benchmarks (needs Google Benchmark)" ON)
set(L1S_SANITIZE "" CACHE STRING "Sanitizers: empty, 'address,undefined' or 'thread'")

find_package(OpenMP REQUIRED COMPONENTS C)
find_package(Threads REQUIRED)
find_package(Hwloc REQUIRED)

# The library: every file of src/ (the CLI lives in src/cli/).
file(GLOB L1S_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.c")
add_library(l1spline_lib ${L1S_SOURCES})
set_target_properties(l1spline_lib PROPERTIES OUTPUT_NAME l1spline
  C_VISIBILITY_PRESET hidden POSITION_INDEPENDENT_CODE ON)
target_include_directories(l1spline_lib
  PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>"
  PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_compile_definitions(l1spline_lib PRIVATE L1S_BUILDING
  L1S_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(l1spline_lib PUBLIC OpenMP::OpenMP_C Threads::Threads
  Hwloc::Hwloc m)
# GLPK for the global L1 baseline (src/global.c); optional.
include(L1sGlpk OPTIONAL)
l1s_target_flags(l1spline_lib)
add_library(l1spline::l1spline ALIAS l1spline_lib)

# The command-line program, at the top of the build tree.
file(GLOB L1S_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.c")
add_executable(l1spline ${L1S_CLI_SOURCES})
target_include_directories(l1spline PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(l1spline PRIVATE l1spline_lib)
target_compile_definitions(l1spline PRIVATE L1S_VERSION_STRING="${PROJECT_VERSION}")
set_target_properties(l1spline PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
l1s_target_flags(l1spline)

if(L1S_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(L1S_BUILD_BENCH AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt")
  add_subdirectory(bench)
endif()

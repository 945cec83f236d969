# SPDX-License-Identifier: BSD-3-Clause
# l1s_bench: Google Benchmark through a small C wrapper (gbench_c.h, the
# project's only C++), with GSL's interpolators as baselines. Skipped
# quietly when Google Benchmark is missing (scripts/setup.sh installs it).
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "l1spline: Google Benchmark not found, benchmarks skipped")
  return()
endif()
find_package(GSL QUIET)
if(NOT GSL_FOUND)
  message(STATUS "l1spline: GSL not found (benchmark baselines), benchmarks skipped")
  return()
endif()
enable_language(CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

file(GLOB L1S_BENCH_SOURCES CONFIGURE_DEPENDS
  "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.c")
add_executable(l1s_bench ${L1S_BENCH_SOURCES} gbench_c.cc)
# src/ for the window solver's internal header (src/window.h); the library
# is static, so its hidden internal symbols link.
target_include_directories(l1s_bench PRIVATE
  "${CMAKE_CURRENT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}/src")
target_link_libraries(l1s_bench PRIVATE l1spline_lib benchmark::benchmark GSL::gsl m)
if(L1S_HAVE_GLOBAL)
  target_link_libraries(l1s_bench PRIVATE l1spline_global_lib)
  target_compile_definitions(l1s_bench PRIVATE L1S_BENCH_HAVE_GLOBAL)
endif()
# The export writers (bench_export.c) live in the command line's modules.
target_link_libraries(l1s_bench PRIVATE l1spline_cli)
l1s_target_flags(l1s_bench)

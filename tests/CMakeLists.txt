# SPDX-License-Identifier: BSD-3-Clause
# One executable per tests/test_*.c, each linked with the support files
# (every other tests/*.c: the oracle and helpers) and registered with ctest.
find_package(CMocka REQUIRED)

file(GLOB L1S_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.c")
file(GLOB L1S_TEST_SUPPORT CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.c")
list(REMOVE_ITEM L1S_TEST_SUPPORT ${L1S_TEST_SOURCES})
if(NOT L1S_HAVE_GLOBAL)
  list(REMOVE_ITEM L1S_TEST_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/test_global.c")
endif()

if(L1S_TEST_SUPPORT)
  add_library(l1s_test_support STATIC ${L1S_TEST_SUPPORT})
  set(l1s_scope PUBLIC)
  l1s_target_flags(l1s_test_support)
else()
  add_library(l1s_test_support INTERFACE)
  set(l1s_scope INTERFACE)
endif()
target_include_directories(l1s_test_support ${l1s_scope} "${CMAKE_CURRENT_SOURCE_DIR}"
  "${PROJECT_SOURCE_DIR}/src")
target_link_libraries(l1s_test_support ${l1s_scope} l1spline_lib CMocka::CMocka m)
if(L1S_HAVE_GLOBAL)
  target_link_libraries(l1s_test_support ${l1s_scope} l1spline_global_lib)
  target_compile_definitions(l1s_test_support ${l1s_scope} L1S_TEST_HAVE_GLOBAL)
endif()

foreach(src ${L1S_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE l1s_test_support)
  l1s_target_flags(${name})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES TIMEOUT 600
    ENVIRONMENT "L1S_CLI=$<TARGET_FILE:l1spline>;L1S_SOURCE_DIR=${PROJECT_SOURCE_DIR};L1S_BINARY_DIR=${PROJECT_BINARY_DIR}")
  # Threaded tests (names containing "thread", "engine", "stream" or
  # "pipeline") carry the label that the TSan build runs.
  if(name MATCHES "engine|stream|pipeline|thread|topology")
    set_tests_properties(${name} PROPERTIES LABELS threads)
  endif()
endforeach()
# Unit tests of the command line's modules (test_plot_*, test_cli_cubic)
# link them rather than include their sources.
foreach(src ${L1S_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  if(name MATCHES "^test_plot_|^test_cli_cubic$")
    target_link_libraries(${name} PRIVATE l1spline_cli)
  endif()
endforeach()
include("${CMAKE_CURRENT_SOURCE_DIR}/install.cmake")
# Fault injection: the interposed allocator and the library driver.
add_subdirectory(fault)
# The DXF export read back by ezdxf (python3-ezdxf; skipped without it).
add_test(NAME test_export_dxf COMMAND /usr/bin/python3
  "${CMAKE_CURRENT_SOURCE_DIR}/test_export_dxf.py" $<TARGET_FILE:l1spline>)
set_tests_properties(test_export_dxf PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

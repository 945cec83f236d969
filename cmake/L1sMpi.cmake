# SPDX-License-Identifier: BSD-3-Clause
# The optional MPI component (README "On a cluster"): the library
# l1spline_mpi (target l1spline::mpi, header l1spline/l1spline_mpi.h,
# pkg-config l1spline-mpi) and the program l1spline-mpi. Built only when
# CMake finds MPI for C; the core library never links MPI.
option(L1S_MPI "Build the MPI component when MPI is found" ON)
if(NOT L1S_MPI)
  return()
endif()
find_package(MPI COMPONENTS C)
if(NOT MPI_C_FOUND)
  message(STATUS "l1spline: MPI not found, the MPI component is skipped")
  return()
endif()

# The library: only the public API of libl1spline (the block fit), so it
# links the shared library and exports its own two functions.
add_library(l1spline_mpi SHARED "${PROJECT_SOURCE_DIR}/src/mpi/mpi_fit.c")
set_target_properties(l1spline_mpi PROPERTIES OUTPUT_NAME l1spline_mpi EXPORT_NAME mpi
  C_VISIBILITY_PRESET hidden VERSION ${PROJECT_VERSION} SOVERSION ${L1S_ABI_VERSION})
target_include_directories(l1spline_mpi PUBLIC ${l1s_public_includes})
target_compile_definitions(l1spline_mpi PRIVATE L1S_MPI_BUILDING)
target_link_libraries(l1spline_mpi PUBLIC l1spline_shared MPI::MPI_C PRIVATE m)
l1s_target_flags(l1spline_mpi)
add_library(l1spline::mpi ALIAS l1spline_mpi)

# The program: MPI-IO reader and writer, and the option parser, .npy header
# parser, fit-failure messages and diagnostics of the single-process
# program (the same options, the same messages).
file(GLOB L1S_MPI_CLI_SOURCES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/src/mpi/cli/*.c")
add_executable(l1spline-mpi ${L1S_MPI_CLI_SOURCES} "${PROJECT_SOURCE_DIR}/src/cli/opts.c"
  "${PROJECT_SOURCE_DIR}/src/cli/diag.c" "${PROJECT_SOURCE_DIR}/src/cli/num.c"
  "${PROJECT_SOURCE_DIR}/src/cli/npy.c" "${PROJECT_SOURCE_DIR}/src/cli/fitmsg.c")
target_include_directories(l1spline-mpi PRIVATE "${PROJECT_SOURCE_DIR}/src"
  "${PROJECT_SOURCE_DIR}/src/cli")
target_link_libraries(l1spline-mpi PRIVATE l1spline_mpi l1spline_shared m)
set_target_properties(l1spline-mpi PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
l1s_target_flags(l1spline-mpi)

if(L1S_INSTALL)
  install(TARGETS l1spline_mpi EXPORT l1splineMpiTargets
    LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}")
  install(TARGETS l1spline-mpi RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
  install(FILES "${PROJECT_SOURCE_DIR}/include/l1spline/l1spline_mpi.h"
    DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/l1spline")
  # Its own CMake package, find_package(l1spline_mpi CONFIG): it finds
  # l1spline and MPI, then defines l1spline::mpi.
  set(l1s_mpi_cmake_dir "${CMAKE_INSTALL_LIBDIR}/cmake/l1spline_mpi")
  install(EXPORT l1splineMpiTargets NAMESPACE l1spline::
    DESTINATION "${l1s_mpi_cmake_dir}")
  include(CMakePackageConfigHelpers)
  configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/l1spline_mpiConfig.cmake.in"
    "${PROJECT_BINARY_DIR}/l1spline_mpiConfig.cmake" INSTALL_DESTINATION "${l1s_mpi_cmake_dir}")
  write_basic_package_version_file("${PROJECT_BINARY_DIR}/l1spline_mpiConfigVersion.cmake"
    COMPATIBILITY SameMinorVersion)
  install(FILES "${PROJECT_BINARY_DIR}/l1spline_mpiConfig.cmake"
    "${PROJECT_BINARY_DIR}/l1spline_mpiConfigVersion.cmake"
    DESTINATION "${l1s_mpi_cmake_dir}")
  # pkg-config: relative to the .pc file, as l1spline.pc (L1sInstall.cmake).
  configure_file("${PROJECT_SOURCE_DIR}/cmake/l1spline-mpi.pc.in"
    "${PROJECT_BINARY_DIR}/l1spline-mpi.pc" @ONLY)
  install(FILES "${PROJECT_BINARY_DIR}/l1spline-mpi.pc"
    DESTINATION "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
endif()

if(L1S_BUILD_TESTS)
  add_subdirectory("${PROJECT_SOURCE_DIR}/tests/mpi" "${PROJECT_BINARY_DIR}/tests/mpi")
endif()

# The benchmark of the distributed fit (scripts/bench_mpi.sh): the library's
# source compiled with its profile hooks (halo exchange, chain, block fit
# timed apart), linked with the core's shared library.
if(L1S_BUILD_BENCH)
  add_executable(bench_mpi "${PROJECT_SOURCE_DIR}/bench/mpi/bench_mpi.c"
    "${PROJECT_SOURCE_DIR}/src/mpi/mpi_fit.c")
  target_compile_definitions(bench_mpi PRIVATE L1S_MPI_PROFILE)
  target_include_directories(bench_mpi PRIVATE ${l1s_public_includes})
  target_link_libraries(bench_mpi PRIVATE l1spline_shared MPI::MPI_C m)
  set_target_properties(bench_mpi PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bench")
  l1s_target_flags(bench_mpi)
endif()

cmake_minimum_required(VERSION 3.25)
project(manikin VERSION 0.1.0 LANGUAGES CXX)

# Open multibody human body models for vehicle safety. See README.md and docs/architecture.md.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# ccache keeps rebuilds on the 2-core machine short.
find_program(MANIKIN_CCACHE ccache)
if(MANIKIN_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${MANIKIN_CCACHE})
endif()

option(MANIKIN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MANIKIN_BUILD_TESTS "Build the test suite" ON)
option(MANIKIN_BUILD_BENCH "Build the benchmarks" ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
# GCC 12 reports std::string concatenation at -O2 as overlapping memcpy (GCC bug 105329,
# a false positive); keep the build output free of noise that hides real warnings.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
# The solver's fixed-size 6x6 algebra runs faster with the host's AVX2/FMA units; the
# binaries are built where they run. AVX-512 stays off: GCC 12 miscompiled a
# std::vector built from an initializer list with it (the PiecewiseLinear tests failed).
# Results are bit-identical from run to run of one build; builds for different CPUs may
# differ in the last bits.
option(MANIKIN_NATIVE "Optimise for the build machine's CPU (-march=native, without AVX-512)" ON)
if(MANIKIN_NATIVE AND NOT MANIKIN_SANITIZE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag("-march=native -mno-avx512f" MANIKIN_HAS_MARCH_NATIVE)
  if(MANIKIN_HAS_MARCH_NATIVE)
    add_compile_options(-march=native -mno-avx512f)
    # GCC 12 flags Eigen's AVX packet code inlined into our files as possibly uninitialised
    # or out of bounds (false positives fixed in GCC 13).
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
      add_compile_options(-Wno-maybe-uninitialized -Wno-array-bounds)
    endif()
  endif()
endif()
if(MANIKIN_SANITIZE)
  # -O1: Eigen at -O0 is two orders of magnitude slower, which made the solver tests take
  # a quarter of an hour; -O1 keeps the sanitizers exact and the stack traces usable.
  add_compile_options(-O1 -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tinyxml2 REQUIRED)
# FindHDF5 probes with a C program, so C must be enabled for it.
enable_language(C)
find_package(HDF5 REQUIRED COMPONENTS C)  # the kinematics file (libcore, private)

add_subdirectory(libcore)
add_subdirectory(injury)
add_subdirectory(sim)
add_subdirectory(scale)
add_subdirectory(render)
add_subdirectory(tools)

# Installation: the libraries as the CMake package `manikin` (find_package(manikin), targets
# manikin::core, manikin::sim, ...), their public headers, and the tools. The exported
# targets carry the Eigen alignment pin (libcore/CMakeLists.txt) but not -march=native,
# which stays a build-machine choice of this project (docs/architecture.md).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(MANIKIN_INSTALLED_LIBRARIES)
foreach(lib manikin_core manikin_sim manikin_scale manikin_injury manikin_render)
  if(TARGET ${lib})
    string(REPLACE "manikin_" "" name ${lib})
    set_target_properties(${lib} PROPERTIES EXPORT_NAME ${name})
    get_target_property(dir ${lib} SOURCE_DIR)
    install(DIRECTORY ${dir}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
    list(APPEND MANIKIN_INSTALLED_LIBRARIES ${lib})
  endif()
endforeach()
install(TARGETS ${MANIKIN_INSTALLED_LIBRARIES} EXPORT manikinTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS manikin-check manikin-sim manikin-injury manikin-jntpos manikin-scale
                manikin-render
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(MANIKIN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/manikin)
install(EXPORT manikinTargets NAMESPACE manikin:: DESTINATION ${MANIKIN_CMAKE_DIR})
configure_package_config_file(cmake/manikinConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/manikinConfig.cmake INSTALL_DESTINATION ${MANIKIN_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/manikinConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/manikinConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/manikinConfigVersion.cmake
        DESTINATION ${MANIKIN_CMAKE_DIR})

if(MANIKIN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(MANIKIN_BUILD_BENCH AND NOT MANIKIN_SANITIZE)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()

cmake_minimum_required(VERSION 3.25)
project(hybrid VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Hybrid dynamical systems (HyEQ style) with event location and certificate checks")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HYBRID_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HYBRID_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(HYBRID_BUILD_APPS "Build the hybridsim program" ON)
option(HYBRID_BUILD_FUZZ "Build the libFuzzer targets of hybridsim's command line and config parser (clang only; fuzz/)" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(HybridLibrary)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)  # header-only: odeint
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode nvecserial sunmatrixdense
             sunlinsoldense sunnonlinsolfixedpoint)

add_compile_options($<$<CXX_COMPILER_ID:GNU,Clang>:-Wall$<SEMICOLON>-Wextra$<SEMICOLON>-Wpedantic>)

add_subdirectory(libhybrid)
add_subdirectory(solvers)
add_subdirectory(models)
add_subdirectory(verification)
if(HYBRID_BUILD_APPS)
  # hybridsim: CLI11 parses the command line, nlohmann/json writes summaries.
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json 3.11 REQUIRED)
  add_subdirectory(apps)
endif()
if(HYBRID_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(HYBRID_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
  add_subdirectory(docs/examples)
endif()
if(HYBRID_BUILD_APPS)
  # The fuzz regression corpus is replayed in every build with tests; the
  # libFuzzer targets need HYBRID_BUILD_FUZZ=ON and clang.
  add_subdirectory(fuzz)
endif()

# Installation: headers, libraries, and a package config so that an outside
# project can `find_package(hybrid REQUIRED)` and link hybrid::core etc.
install(EXPORT hybridTargets NAMESPACE hybrid:: FILE hybridTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hybrid)
configure_package_config_file(cmake/hybridConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/hybridConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hybrid)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hybridConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hybridConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/hybridConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hybrid)

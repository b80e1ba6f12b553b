cmake_minimum_required(VERSION 3.18)
project(fracpp VERSION 0.1.0 LANGUAGES CXX)

option(FRACPP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(FRACPP_BUILD_PYTHON "Build the pybind11 module fracpp._core" OFF)
option(FRACPP_STRICT "Treat compiler warnings as errors" OFF)
option(FRACPP_BUILD_BENCH "Build the Google Benchmark timings under bench/cpp" OFF)
include(cmake/fracppSanitize.cmake)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# ccache, where installed, lets the Python build and the C++ build (and several checkouts) share
# one compile of the library.
find_program(FRACPP_CCACHE ccache)
if(FRACPP_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${FRACPP_CCACHE})
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(SUNDIALS CONFIG REQUIRED)
find_package(NLopt CONFIG REQUIRED)
include(cmake/fracppDependencies.cmake)

add_library(fracpp_warnings INTERFACE)
target_compile_options(fracpp_warnings INTERFACE -Wall -Wextra $<$<BOOL:${FRACPP_STRICT}>:-Werror>)

file(GLOB_RECURSE FRACPP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cpp/src/*.cpp)
add_library(fracpp ${FRACPP_SOURCES})
add_library(fracpp::fracpp ALIAS fracpp)
target_include_directories(fracpp PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/cpp/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(fracpp
  PUBLIC Eigen3::Eigen
  PRIVATE ${FRACPP_SUNDIALS_TARGETS} ${FRACPP_NLOPT_TARGET} $<BUILD_INTERFACE:fracpp_warnings>)
target_compile_features(fracpp PUBLIC cxx_std_17)
set_target_properties(fracpp PROPERTIES EXPORT_NAME fracpp)

if(FRACPP_BUILD_PYTHON)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG REQUIRED)
  file(GLOB FRACPP_BINDINGS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bindings/*.cpp)
  pybind11_add_module(_core ${FRACPP_BINDINGS})
  target_link_libraries(_core PRIVATE fracpp fracpp_warnings)
  install(TARGETS _core DESTINATION fracpp)
endif()

if(FRACPP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()

# The firmware in the loop (issue 17): simavr runs build/firmware/peltier.elf against the plant.
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(SIMAVR QUIET IMPORTED_TARGET simavr)
endif()
set(FRACPP_HIL_DEFAULT OFF)
if(SIMAVR_FOUND)
  set(FRACPP_HIL_DEFAULT ON)
endif()
option(FRACPP_BUILD_HIL "Build fracpp-peltier-hil (needs simavr's libsimavr-dev)" ${FRACPP_HIL_DEFAULT})
if(FRACPP_BUILD_HIL)
  if(NOT SIMAVR_FOUND)
    message(FATAL_ERROR "FRACPP_BUILD_HIL needs simavr (pkg-config simavr; apt-get install libsimavr-dev libelf-dev)")
  endif()
  add_subdirectory(cpp/tools/peltier_hil)
endif()

if(FRACPP_BUILD_BENCH)
  add_subdirectory(bench/cpp)
endif()

if(FRACPP_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(NOT SKBUILD)
  install(TARGETS fracpp EXPORT fracppTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY cpp/include/fracpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT fracppTargets NAMESPACE fracpp:: FILE fracppTargets.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fracpp)
  configure_package_config_file(cmake/fracppConfig.cmake.in
    ${PROJECT_BINARY_DIR}/fracppConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fracpp)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/fracppConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/fracppConfig.cmake ${PROJECT_BINARY_DIR}/fracppConfigVersion.cmake
    cmake/fracppDependencies.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fracpp)
endif()

cmake_minimum_required(VERSION 3.22)
project(tangle VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TANGLE_WERROR "Treat warnings as errors" ON)
option(BUILD_SHARED_LIBS "Build the tangle library as a shared library" OFF)
# Position-independent everywhere: a shared library or a Python module can link the static one.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
option(TANGLE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TANGLE_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ON)
option(TANGLE_BUILD_FUZZ "Build the libFuzzer targets (clang; see make fuzz)" OFF)
option(TANGLE_BUILD_PYTHON "Build the Python module (pybind11; not with sanitizers)" ON)
set(TANGLE_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl 0.7 REQUIRED)
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(ompl 1.5 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(tinyxml2 REQUIRED)
# Orocos KDL: the validator's own forward kinematics (a second opinion on the planner's).
find_package(orocos_kdl REQUIRED)
# Debian ships cpp-httplib compiled, with a pkg-config file and no CMake package; its flags
# (OpenSSL, zlib, brotli support) must match wherever httplib.h is included.
find_package(PkgConfig REQUIRED)
pkg_check_modules(httplib REQUIRED IMPORTED_TARGET cpp-httplib)
# Debian's omplConfig gives variables, not a target: wrap them in one (the installed package
# config does the same with this file).
include(${PROJECT_SOURCE_DIR}/cmake/tangleOmplTarget.cmake)

# Warnings and sanitizers are applied per target through this interface library.
add_library(tangle_options INTERFACE)
# GCC 12 false positives: -Wrestrict on std::string concatenation (GCC bug 105329) and
# -Wuse-after-free inside Eigen's resize (GCC bug 104069).
target_compile_options(tangle_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wno-restrict -Wno-use-after-free
                                                $<$<BOOL:${TANGLE_WERROR}>:-Werror>)
if(TANGLE_SANITIZE)
  target_compile_options(tangle_options INTERFACE -fsanitize=${TANGLE_SANITIZE} -fno-omit-frame-pointer
                                                  -fno-sanitize-recover=all)
  target_link_options(tangle_options INTERFACE -fsanitize=${TANGLE_SANITIZE})
endif()

# Shared: the installed libraries, program and Python module find libtangle_*.so by a path
# relative to themselves, wherever the prefix is (the targets add their own part).
include(GNUInstallDirs)
if(BUILD_SHARED_LIBS)
  set(CMAKE_INSTALL_RPATH "$ORIGIN")
endif()

add_subdirectory(src)
add_subdirectory(app)

# The data the programs find at run time (util/DataPaths.h): <prefix>/share/tangle.
include(GNUInstallDirs)
install(DIRECTORY problems robots DESTINATION ${CMAKE_INSTALL_DATADIR}/tangle)
install(DIRECTORY web/dist DESTINATION ${CMAKE_INSTALL_DATADIR}/tangle/web OPTIONAL)
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/tangle)

if(TANGLE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# The Python module, for Debian's own Python (pybind11 and numpy are its packages): a Python
# from elsewhere on PATH (pyenv) would not find them.
if(TANGLE_BUILD_PYTHON AND NOT TANGLE_SANITIZE)
  if(EXISTS /usr/bin/python3 AND NOT Python3_EXECUTABLE)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  add_subdirectory(python)
endif()
if(TANGLE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(TANGLE_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

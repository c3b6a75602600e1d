cmake_minimum_required(VERSION 3.25)
# C is enabled because FindHDF5 probes the HDF5 compiler wrapper with a C program.
project(dustdem VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(DUSTDEM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DUSTDEM_NATIVE "Optimise for the build machine (-march=native); not portable" OFF)
option(DUSTDEM_WERROR "Treat warnings as errors on dustdem's own targets" ON)
option(DUSTDEM_BUILD_TESTS "Build the googletest suites" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(dustdem_warnings)
# Install layout (cmake/dustdem_install.cmake): headers keep their engine/, io/, ... folders
# below include/dustdem, so `#include "engine/setup/bpca.hpp"` works in both trees.
include(GNUInstallDirs)
set(DUSTDEM_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/dustdem)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(MPI REQUIRED COMPONENTS C CXX)

set(HDF5_PREFER_PARALLEL TRUE)
# HL: the dimension scales (H5DS) that /grid and /reduced carry for netCDF tools.
find_package(HDF5 REQUIRED COMPONENTS C HL)
if(NOT HDF5_IS_PARALLEL)
    message(FATAL_ERROR
        "dustdem needs a parallel (MPI) build of HDF5, but the HDF5 found "
        "(${HDF5_C_INCLUDE_DIRS}) is serial. On Debian 12 install libhdf5-openmpi-dev "
        "(jobs/setup-debian.sh does), or point HDF5_ROOT at a parallel HDF5.")
endif()

# The version string: git describe of the source tree, asked at every build
# (cmake/dustdem_build_info.cmake, run by campaign/CMakeLists.txt), so a rebuild after a pull
# names the new commit. A source tree without .git (a container build, an archive) can be
# told its commit: -DDUSTDEM_GIT_COMMIT=... (the Dockerfile's build argument of the same
# name); a commit given so is used as it is.
find_package(Git QUIET)
set(DUSTDEM_GIT_COMMIT_GIVEN "")
if(DEFINED CACHE{DUSTDEM_GIT_COMMIT} AND NOT "$CACHE{DUSTDEM_GIT_COMMIT}" STREQUAL "")
    set(DUSTDEM_GIT_COMMIT_GIVEN "$CACHE{DUSTDEM_GIT_COMMIT}")
endif()

add_subdirectory(engine)
add_subdirectory(analysis)
add_subdirectory(io)
add_subdirectory(campaign)
add_subdirectory(cli)
include(dustdem_install)

if(DUSTDEM_BUILD_TESTS)
    find_package(GTest REQUIRED)
    enable_testing()
    add_subdirectory(tests)
endif()

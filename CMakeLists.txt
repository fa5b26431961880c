cmake_minimum_required(VERSION 3.25)
project(astromic VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Flutter of mistuned turbomachinery blade rows")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ASTROMIC_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(ASTROMIC_BUILD_TESTS "Build the test suite" ON)
option(ASTROMIC_BUILD_BENCHMARKS "Build the benchmarks in bench/" OFF)

# No -march=native: host and plugins must agree on Eigen's alignment, and
# the ABI handshake checks it (sdk/include/astromic/plugin.hpp).
add_compile_options(-Wall -Wextra -Wpedantic)
# GCC 12 reports -Wrestrict on ordinary std::string concatenation at -O2
# (GCC bug 105329, fixed in 13); it is a false positive.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(ASTROMIC_WARNINGS_AS_ERRORS)
  add_compile_options(-Werror)
endif()

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(tomlplusplus QUIET)
if(NOT tomlplusplus_FOUND)
  find_path(TOMLPP_INCLUDE_DIR toml++/toml.h REQUIRED)
  add_library(tomlplusplus::tomlplusplus INTERFACE IMPORTED)
  target_include_directories(tomlplusplus::tomlplusplus INTERFACE ${TOMLPP_INCLUDE_DIR})
endif()
find_package(Threads REQUIRED)
# results.json, manifest.json and --json output (nlohmann-json3-dev, headers only).
find_package(nlohmann_json 3.10 REQUIRED)
# SHA-256 digests of configs and plugins in the manifest (libssl-dev).
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)
# Optional: NLopt (libnlopt-cxx-dev) for the mistuning_design analysis.
find_package(NLopt CONFIG QUIET)
# Counter-based random streams of the mistuning statistics (librandom123-dev, headers only).
find_path(ASTROMIC_RANDOM123_INCLUDE_DIR Random123/philox.h
          DOC "Random123 headers (Debian: librandom123-dev)" REQUIRED)
# MPI (Open MPI: libopenmpi-dev) spreads independent work units over ranks;
# optional: without it, astromic refuses to run as several ranks.
set(ASTROMIC_MPI AUTO CACHE STRING "Distribute work units with MPI: AUTO, ON or OFF")
set_property(CACHE ASTROMIC_MPI PROPERTY STRINGS AUTO ON OFF)
set(ASTROMIC_WITH_MPI OFF)
if(NOT ASTROMIC_MPI STREQUAL "OFF")
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    set(ASTROMIC_WITH_MPI ON)
    message(STATUS "astromic: MPI found: `mpirun -n N astromic run CONFIG` distributes work units")
  elseif(ASTROMIC_MPI STREQUAL "ON")
    message(FATAL_ERROR "ASTROMIC_MPI=ON but no MPI found (install libopenmpi-dev openmpi-bin)")
  else()
    message(STATUS "astromic: MPI not found (libopenmpi-dev): built without it, runs as one process")
  endif()
endif()

set(ASTROMIC_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/plugins)
set(ASTROMIC_INSTALL_PLUGIN_DIR ${CMAKE_INSTALL_LIBDIR}/astromic/plugins)

# Version and git commit, baked in at configure time and stamped on every
# results manifest.
execute_process(COMMAND git rev-parse --short=12 HEAD
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE ASTROMIC_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT ASTROMIC_GIT_COMMIT)
  set(ASTROMIC_GIT_COMMIT "unknown")
endif()

add_subdirectory(sdk)

# LAPACKE and OpenBLAS for the aero plugins' dense solves and products (the
# eigensolver, framework/eigen, finds the same libraries for zggev).
find_path(ASTROMIC_LAPACKE_INCLUDE_DIR lapacke.h REQUIRED)
find_library(ASTROMIC_LAPACKE_LIBRARY lapacke REQUIRED)
find_library(ASTROMIC_OPENBLAS_LIBRARY openblas REQUIRED)
add_library(astromic_dense_lapack INTERFACE)
target_include_directories(astromic_dense_lapack INTERFACE ${ASTROMIC_LAPACKE_INCLUDE_DIR})
target_link_libraries(astromic_dense_lapack INTERFACE ${ASTROMIC_LAPACKE_LIBRARY}
                                                      ${ASTROMIC_OPENBLAS_LIBRARY})

# Numerics shared by the cascade theories (internal static library).
add_subdirectory(plugins/numerics)

# Every plugin folder builds a static adapter library (built-in use) and a
# MODULE library loaded at run time with Boost.DLL.
set(ASTROMIC_PLUGIN_DIRS
    beam_galerkin typical_section smith_subsonic adamczyk_goldstein theodorsen
    mistuning cascade_solvers)
foreach(dir IN LISTS ASTROMIC_PLUGIN_DIRS)
  if(EXISTS ${CMAKE_SOURCE_DIR}/plugins/${dir}/CMakeLists.txt)
    add_subdirectory(plugins/${dir})
  endif()
endforeach()
if(EXISTS ${CMAKE_SOURCE_DIR}/framework/eigen/CMakeLists.txt)
  add_subdirectory(framework/eigen)
endif()

add_subdirectory(framework)

option(ASTROMIC_BUILD_PYTHON "Build the Python module (needs pybind11-dev, python3-dev, python3-numpy)" ON)
set(ASTROMIC_PYTHON_MODULE_BUILT OFF)
if(ASTROMIC_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(ASTROMIC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ASTROMIC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

cmake_minimum_required(VERSION 3.25)
project(thermodem VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Build types: RelWithAssert (default; -O3, assertions kept) and Asan (ASan + UBSan).
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithAssert)
endif()
# -fno-math-errno: sqrt becomes one instruction (no errno branch); the results are unchanged.
set(CMAKE_CXX_FLAGS_RELWITHASSERT "-O3 -g -fno-math-errno")
set(CMAKE_CXX_FLAGS_ASAN "-O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined")
set(CMAKE_EXE_LINKER_FLAGS_ASAN "-fsanitize=address,undefined")
set(CMAKE_SHARED_LINKER_FLAGS_ASAN "-fsanitize=address,undefined")
# Tsan (ThreadSanitizer) and Fuzz (libFuzzer + ASan + UBSan) are clang builds (tools/build.sh
# sets the compiler): clang's OpenMP runtime with the Archer tool makes TSan OpenMP-aware.
set(CMAKE_C_FLAGS_TSAN "-O1 -g -fsanitize=thread")
set(CMAKE_CXX_FLAGS_TSAN "-O1 -g -fsanitize=thread")
set(CMAKE_EXE_LINKER_FLAGS_TSAN "-fsanitize=thread")
set(CMAKE_C_FLAGS_FUZZ "-O1 -g -fsanitize=fuzzer-no-link,address,undefined")
set(CMAKE_CXX_FLAGS_FUZZ "-O1 -g -fsanitize=fuzzer-no-link,address,undefined")
set(CMAKE_EXE_LINKER_FLAGS_FUZZ "-fsanitize=address,undefined")

add_compile_options(-Wall -Wextra -Wpedantic)

# Every user builds from source, so the release build may use the machine's vector units
# (the lattice kernel reaches ~90% of the STREAM triad with them, ~85% with SSE2 only).
option(THERMODEM_NATIVE "compile the release build with -march=native" ON)
if(THERMODEM_NATIVE AND CMAKE_BUILD_TYPE STREQUAL "RelWithAssert")
  add_compile_options(-march=native)
  # programs built against the library use the same vector units (Eigen's alignment of its
  # fixed-size types depends on them): thermodem_core passes the flag on (src/CMakeLists.txt)
  set(THERMODEM_INTERFACE_FLAGS -march=native)
endif()

# Before any find_package: CGAL's configuration defines BUILD_TESTING (OFF) otherwise, and a
# fresh build tree would then have no tests.
include(CTest)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenMP REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL REQUIRED)
find_package(NLopt REQUIRED)
find_package(ZLIB REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
# voro++ (Debian's voro++-dev) has no CMake package: its library and headers by path.
find_library(VORO_LIBRARY voro++ REQUIRED)
find_path(VORO_INCLUDE_DIR voro++/voro++.hh REQUIRED)

include(GNUInstallDirs)
# The Python package's folder under the install prefix; the program finds it relative to
# itself (bin/../THERMODEM_PYTHON_DIR), the build tree's in BUILD/python.
set(THERMODEM_PYTHON_DIR "lib/python3/dist-packages" CACHE STRING
    "folder of the thermodem Python package, relative to the install prefix")

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
add_subdirectory(src)
add_subdirectory(python)
include(cmake/install.cmake)

if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(CMAKE_BUILD_TYPE STREQUAL "Fuzz")
  add_subdirectory(fuzz)
endif()

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_subdirectory(bench)
endif()

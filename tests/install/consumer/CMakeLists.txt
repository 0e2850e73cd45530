# A program of a thermodem user, built against the installed package (tests/install).
cmake_minimum_required(VERSION 3.25)
project(thermodem_consumer C CXX) # C: HDF5's CMake module compiles a C test
set(CMAKE_CXX_STANDARD 20)
find_package(thermodem REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE thermodem::thermodem_core)

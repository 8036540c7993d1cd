# SPDX-License-Identifier: MIT
# A project of your own that uses an installed libfuzzyq: it defines a model in C++ (a double
# integrator), solves it, saves the solution, loads it back, evaluates its policy and draws its
# figures (with the installation's plot.py, found by find_package as fuzzyq_PLOT_SCRIPT).
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/libfuzzyq/is/installed
#   cmake --build build && build/custom_model solution-dir
cmake_minimum_required(VERSION 3.25)
project(custom_model LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(fuzzyq 0.2 CONFIG REQUIRED)
add_executable(custom_model main.cpp)
target_link_libraries(custom_model PRIVATE fuzzyq::fuzzyq)
target_compile_definitions(custom_model PRIVATE FUZZYQ_PLOT_SCRIPT="${fuzzyq_PLOT_SCRIPT}")

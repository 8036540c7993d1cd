# SPDX-License-Identifier: MIT
# A consumer project: proves that an installed libfuzzyq is found with find_package and links.
cmake_minimum_required(VERSION 3.25)
project(fuzzyq_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(fuzzyq 0.2 CONFIG REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE fuzzyq::fuzzyq)

# SPDX-License-Identifier: MIT
# A consumer project: proves that an installed libfuzzyq is found with find_package and links.
cmake_minimum_required(VERSION 3.25)
project(fuzzyq_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(fuzzyq 0.2 CONFIG REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE fuzzyq::fuzzyq)
# The layers by the names docs/API.md gives them, and the distributed solver's header where the
# installation has it.
foreach(layer kernels engine io problems)
  if(NOT TARGET fuzzyq::${layer})
    message(FATAL_ERROR "the installed package has no target fuzzyq::${layer}")
  endif()
endforeach()
if(TARGET fuzzyq::distributed)
  get_target_property(dirs fuzzyq::distributed INTERFACE_INCLUDE_DIRECTORIES)
  find_file(distributed_header fuzzyq/distributed.hpp PATHS ${dirs} NO_DEFAULT_PATH REQUIRED)
endif()

# SPDX-License-Identifier: MIT
# fuzzyq_cpu_target_copies(PREFIX SOURCES... [TARGETS...] [LEAN_BASELINE] LINK targets...): one
# OBJECT library PREFIX_<target> per CPU target of the kernels (FUZZYQ_KERNEL_TARGETS: baseline,
# avx2, avx512, or the TARGETS given among them), each compiling SOURCES with
# FUZZYQ_KERNEL_TARGET_ID set (kernels/src/target.hpp) and linking LINK privately. LEAN_BASELINE:
# where other targets are compiled too, the baseline copy is compiled with FUZZYQ_KERNEL_LEAN=1
# (target.hpp: its general bodies only). Sets, in the caller's scope, PREFIX_OBJECTS (their
# objects, for a library's sources) and PREFIX_HAVE (FUZZYQ_KERNELS_HAVE_<TARGET> for each target
# beyond the baseline, for the file that dispatches).
function(fuzzyq_cpu_target_copies prefix)
  cmake_parse_arguments(PARSE_ARGV 1 arg "LEAN_BASELINE" "" "SOURCES;TARGETS;LINK")
  set(targets ${FUZZYQ_KERNEL_TARGETS})
  if(arg_TARGETS)
    set(targets)
    foreach(target IN LISTS arg_TARGETS)
      if(target IN_LIST FUZZYQ_KERNEL_TARGETS)
        list(APPEND targets ${target})
      endif()
    endforeach()
  endif()
  list(LENGTH FUZZYQ_KERNEL_TARGETS copies)
  set(objects)
  set(have)
  foreach(target IN LISTS targets)
    set(id 0)
    if(target STREQUAL "avx2")
      set(id 1)
    elseif(target STREQUAL "avx512")
      set(id 2)
    endif()
    add_library(${prefix}_${target} OBJECT ${arg_SOURCES})
    target_compile_definitions(${prefix}_${target} PRIVATE FUZZYQ_KERNEL_TARGET_ID=${id})
    if(arg_LEAN_BASELINE AND target STREQUAL "baseline" AND copies GREATER 1)
      target_compile_definitions(${prefix}_${target} PRIVATE FUZZYQ_KERNEL_LEAN=1)
    endif()
    target_include_directories(${prefix}_${target} PRIVATE ${PROJECT_SOURCE_DIR}/kernels/include
                                                           ${PROJECT_SOURCE_DIR}/kernels/src)
    target_link_libraries(${prefix}_${target} PRIVATE ${arg_LINK})
    list(APPEND objects $<TARGET_OBJECTS:${prefix}_${target}>)
    if(NOT target STREQUAL "baseline")
      string(TOUPPER ${target} upper)
      list(APPEND have FUZZYQ_KERNELS_HAVE_${upper})
    endif()
  endforeach()
  set(${prefix}_OBJECTS ${objects} PARENT_SCOPE)
  set(${prefix}_HAVE ${have} PARENT_SCOPE)
endfunction()

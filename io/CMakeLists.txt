# SPDX-License-Identifier: MIT
# Saved solutions and compiled tables on disk (docs/FORMATS.md). JSON stays in this target: the
# engine and the kernels never see it.
add_library(fuzzyq_io
  src/checkpoint_files.cpp
  src/checkpoint_recorder.cpp
  src/draw_figures.cpp
  src/figure_data.cpp
  src/mat_file.cpp
  src/plan_wisdom_file.cpp
  src/problem_identity.cpp
  src/solution_files.cpp
  src/solution_verification.cpp
  src/table_files.cpp)
add_library(fuzzyq::io ALIAS fuzzyq_io)
target_include_directories(fuzzyq_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(fuzzyq_io
  PUBLIC fuzzyq_engine
  PRIVATE nlohmann_json::nlohmann_json spdlog::spdlog PkgConfig::MATIO PkgConfig::XXHASH
          $<BUILD_INTERFACE:fuzzyq_flags>)
# Where draw_figures finds plot.py when the program's own share/fuzzyq does not hold it: the
# prefix this build installs into, and the source tree (first for programs of the build tree).
target_compile_definitions(fuzzyq_io PRIVATE
  FUZZYQ_BUILD_DIR="${PROJECT_BINARY_DIR}"
  FUZZYQ_INSTALLED_PLOT_SCRIPT="${CMAKE_INSTALL_FULL_DATADIR}/fuzzyq/plot.py"
  FUZZYQ_SOURCE_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot.py")

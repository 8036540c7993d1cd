// SPDX-License-Identifier: MIT
// The library logs through its own logger: nothing on stdout by default, and to the application's
// logger once it is given one.
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>
#include <unistd.h>
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "fuzzyq/log.hpp"
#include "fuzzyq/problems/navigation.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"

namespace {

// What `f` writes to the process's stdout (file descriptor 1).
template <class F>
std::string captured_stdout(F&& f) {
  const auto path = std::filesystem::temp_directory_path() / "fuzzyq-log-test-stdout";
  std::fflush(stdout);
  const int saved = dup(STDOUT_FILENO);
  REQUIRE(saved >= 0);
  std::FILE* file = std::fopen(path.c_str(), "w");
  REQUIRE(file != nullptr);
  dup2(fileno(file), STDOUT_FILENO);
  f();
  std::fflush(stdout);
  dup2(saved, STDOUT_FILENO);
  close(saved);
  std::fclose(file);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  std::filesystem::remove(path);
  return text.str();
}

void compile_and_solve() {
  const auto model = fuzzyq::compile_model(fuzzyq::navigation_uniform_problem());
  CHECK(fuzzyq::solve(model, fuzzyq::Variant::parallel, {}).iterations == 343);
}

}  // namespace

TEST_CASE("the library writes nothing to stdout, and logs to the logger it is given", "[log]") {
  // spdlog's default logger writes to stdout: the library must not use it.
  fuzzyq::set_logger(nullptr);
  CHECK(fuzzyq::logger() != spdlog::default_logger());
  CHECK(fuzzyq::logger()->level() == spdlog::level::warn);
  CHECK(captured_stdout(compile_and_solve).empty());

  std::ostringstream lines;
  auto mine = std::make_shared<spdlog::logger>(
      "application", std::make_shared<spdlog::sinks::ostream_sink_mt>(lines));
  mine->set_level(spdlog::level::info);
  fuzzyq::set_logger(mine);
  CHECK(captured_stdout(compile_and_solve).empty());
  CHECK_THAT(lines.str(), Catch::Contains("compiling navigation-uniform"));
  fuzzyq::set_logger(nullptr);
  CHECK(fuzzyq::logger() != mine);
}

// SPDX-License-Identifier: MIT
// The figure data the library computes for any model (fuzzyq::figure_data): the slice, the
// policies on it, the trajectories and the convergence, and the options it refuses.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "fuzzyq/figures.hpp"
#include "fuzzyq/policy.hpp"
#include "fuzzyq/problems/problem_file.hpp"
#include "fuzzyq/transition_compiler.hpp"

using Catch::Matchers::Contains;

TEST_CASE("figure data holds the policies on the slice, the trajectories and the convergence",
          "[figures]") {
  const auto def = fuzzyq::builtin_definition("pendulum-swingup");
  const auto& p = def.problem;
  const auto result = fuzzyq::solve(fuzzyq::compile_model(p), fuzzyq::Variant::serial, def.options);
  fuzzyq::FigureOptions o;
  o.samples = 11;
  o.gamma = def.options.gamma;
  o.starts = {{-3.0, 0.0}, {1.0, 2.0}};
  o.seconds = 0.5;
  const auto d = nlohmann::json::parse(fuzzyq::figure_data(p, result.theta, {result}, o));
  const auto& slice = d.at("slice");
  CHECK(slice.at("samples").size() == 11 * 11);
  CHECK(slice.at("centers").size() == p.partition.size());  // a 2-D model: its whole grid
  // The crisp policy at each center is the library's GreedyPolicy there.
  const fuzzyq::GreedyPolicy crisp(p, result.theta);
  std::vector<double> u(1);
  for (const auto& c : slice.at("centers")) {
    crisp.act(std::vector<double>{c.at("x").get<double>(), c.at("y").get<double>()}, u);
    CHECK(c.at("u").at(0).get<double>() == u[0]);
  }
  // Two trajectories of 0.5 s at Ts = 0.005: 100 steps each, from the given starts.
  REQUIRE(d.at("trajectories").size() == 2);
  CHECK(d.at("trajectories")[1].at("states").size() == 101);
  CHECK(d.at("trajectories")[1].at("states")[0] == std::vector<double>{1.0, 2.0});
  CHECK(d.at("convergence").at("serial").at("deltas").size() ==
        static_cast<std::size_t>(result.iterations));
  CHECK(d.at("state_labels")[0] == "angle [rad]");
}

TEST_CASE("figure options out of range are refused with the value named", "[figures][validation]") {
  const auto def = fuzzyq::builtin_definition("navigation-uniform");
  const std::vector<double> theta(def.problem.partition.size() * def.problem.actions.size(), 0.0);
  const auto refused = [&](const fuzzyq::FigureOptions& o, const std::string& what) {
    INFO(what);
    CHECK_THROWS_WITH(fuzzyq::figure_data(def.problem, theta, {}, o), Contains(what));
    CHECK_THROWS_WITH(fuzzyq::figure_data_bytes(def.problem, o), Contains(what));
  };
  fuzzyq::FigureOptions o;
  o.x_axis = 4;
  refused(o, "the slice's axes 4 and 1 must be two different state components of the 4");
  o = {};
  o.x_axis = 1;
  refused(o, "the slice's axes 1 and 1");
  o = {};
  o.at = {0.0, 0.0};
  refused(o, "the slice's state has 2 components; model 'navigation-uniform' has 4");
  o = {};
  o.starts = {{0.0, 0.0, 0.0}};
  refused(o, "start 0 has 3 components");
  o = {};
  o.samples = 1;
  refused(o, "samples = 1 must be between 2 and 1000");
  o = {};
  o.seconds = 1e9;
  refused(o, "at most 1e6 are drawn");
  // Another plane: the model's own starts (which lie in its plane) give way to that plane's
  // corners.
  o = {};
  o.x_axis = 2;
  o.y_axis = 3;
  o.samples = 3;
  o.seconds = 0.1;
  const auto d = nlohmann::json::parse(fuzzyq::figure_data(def.problem, theta, {}, o));
  REQUIRE(d.at("trajectories").size() == 4);
  CHECK(d.at("trajectories")[0].at("states")[0] == std::vector<double>{0, 0, -2, -2});
  CHECK(d.at("slice").at("arrows") == false);
  CHECK(d.at("delta").is_null());
}

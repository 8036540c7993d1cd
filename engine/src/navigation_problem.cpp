// SPDX-License-Identifier: MIT
#include "fuzzyq/navigation_problem.hpp"

#include <memory>

#include "fuzzyq/navigation.hpp"

namespace fuzzyq {

std::vector<double> paper_position_centers() { return {-5, -2, -0.3, -0.1, 0, 0.1, 0.3, 2, 5}; }

// The paper's goal points (-0.3 ... 0.3) are kept. Around bump 1 at (0, -2.3), sigma (2.5, 1.5):
// cx gets centers at +-1 and +-2.5 (one sigma_x), cy at -2.3 and one sigma_y either side (-3.8,
// -0.8). Around bump 2 at (4.7, 1), sigma (1.5, 2): cx gets 4.7 and 3.2 (one sigma_x inside the
// border), cy gets 1 and 3 (one sigma_y above; -0.8 already serves below).
std::vector<double> varying_cx_centers() {
  return {-5, -2.5, -1, -0.3, -0.1, 0, 0.1, 0.3, 1, 2.5, 3.2, 4.7, 5};
}
std::vector<double> varying_cy_centers() {
  return {-5, -3.8, -2.3, -0.8, -0.3, -0.1, 0, 0.1, 0.3, 1, 3, 5};
}

std::vector<double> paper_velocity_centers() { return {-2, 0, 2}; }
std::vector<std::vector<double>> paper_force_values() { return {{-1, 0, 1}, {-1, 0, 1}}; }

namespace {
Problem navigation(std::string name, DampingLandscape damping, std::vector<double> cx,
                   std::vector<double> cy) {
  ProductPartition partition({TriangularPartition(std::move(cx)),
                              TriangularPartition(std::move(cy)),
                              TriangularPartition(paper_velocity_centers()),
                              TriangularPartition(paper_velocity_centers())});
  return Problem{std::move(name), std::make_shared<NavigationModel>(std::move(damping)),
                 std::move(partition), ActionGrid(paper_force_values())};
}
}  // namespace

Problem navigation_uniform_problem() {
  return navigation("navigation-uniform", DampingLandscape::uniform(), paper_position_centers(),
                    paper_position_centers());
}

Problem navigation_varying_problem() {
  return navigation("navigation-varying", DampingLandscape::varying(), varying_cx_centers(),
                    varying_cy_centers());
}

}  // namespace fuzzyq

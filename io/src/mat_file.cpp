// SPDX-License-Identifier: MIT
#include "fuzzyq/mat_file.hpp"

#include <fmt/format.h>
#include <matio.h>
#include <algorithm>
#include <memory>
#include <string>

#include "fuzzyq/errors.hpp"

namespace fuzzyq {

namespace {

struct MatCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFreer {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using Var = std::unique_ptr<matvar_t, VarFreer>;

// A rows x cols double matrix from column-major data (matio copies it).
Var matrix(const char* name, std::size_t rows, std::size_t cols, const double* data) {
  std::size_t dims[2] = {rows, cols};
  return Var(
      Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(data), 0));
}

Var text(const char* name, const std::string& s) {
  std::size_t dims[2] = {1, s.size()};
  return Var(Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UTF8, 2, dims, const_cast<char*>(s.data()), 0));
}

// A 1 x n cell of row vectors.
Var cell_of_rows(const char* name, const std::vector<std::vector<double>>& rows) {
  std::size_t dims[2] = {1, rows.size()};
  Var cell(Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0));
  for (std::size_t i = 0; cell && i < rows.size(); ++i) {
    Var element = matrix(nullptr, 1, rows[i].size(), rows[i].data());
    if (!element) return nullptr;
    Mat_VarSetCell(cell.get(), static_cast<int>(i), element.release());  // the cell owns it now
  }
  return cell;
}

// For each C-order index (last component fastest) over `counts`, its first-fastest index.
std::vector<std::size_t> first_fastest(const std::vector<std::size_t>& counts) {
  std::size_t total = 1;
  for (std::size_t n : counts) total *= n;
  std::vector<std::size_t> out(total);
  std::vector<std::size_t> k(counts.size(), 0);
  for (std::size_t c = 0; c < total; ++c) {
    std::size_t f = 0, stride = 1;
    for (std::size_t l = 0; l < counts.size(); ++l) {
      f += k[l] * stride;
      stride *= counts[l];
    }
    out[c] = f;
    for (std::size_t l = counts.size(); l-- > 0;) {  // advance, last fastest
      if (++k[l] < counts[l]) break;
      k[l] = 0;
    }
  }
  return out;
}

}  // namespace

void write_solution_mat(const std::filesystem::path& file, const Problem& problem,
                        const std::vector<SolveResult>& results) {
  const auto fail = [&](const std::string& what) {
    return IoError(fmt::format("cannot write the MATLAB file '{}': {}", file.string(), what));
  };
  std::unique_ptr<mat_t, MatCloser> mat(Mat_CreateVer(file.c_str(), nullptr, MAT_FT_MAT5));
  if (!mat) throw fail("matio cannot create it");
  std::vector<std::string> written;
  const auto write = [&](Var v, const std::string& name) {
    if (!v) throw fail(fmt::format("matio cannot make the variable {}", name));
    if (Mat_VarWrite(mat.get(), v.get(), MAT_COMPRESSION_NONE) != 0)
      throw fail(fmt::format("writing {} failed", name));
    written.push_back(name);
  };

  std::vector<std::size_t> state_counts, action_counts;
  std::vector<std::vector<double>> xgrids;
  for (std::size_t k = 0; k < problem.partition.dims(); ++k) {
    state_counts.push_back(problem.partition.dim(k).size());
    xgrids.push_back(problem.partition.dim(k).centers());
  }
  for (const auto& values : problem.actions.values()) action_counts.push_back(values.size());
  const std::vector<std::size_t> row_of = first_fastest(state_counts);
  const std::vector<std::size_t> col_of = first_fastest(action_counts);
  const std::size_t n = row_of.size(), m = col_of.size();

  write(cell_of_rows("xgrids", xgrids), "xgrids");
  write(cell_of_rows("ugrids", problem.actions.values()), "ugrids");
  write(text("problem", problem.name), "problem");
  if (!results.empty()) {
    const double gamma = results.front().options.gamma;
    write(matrix("gamma", 1, 1, &gamma), "gamma");
  }
  std::vector<double> column_major(n * m);
  for (const SolveResult& r : results) {
    if (r.theta.size() != n * m) {
      throw std::invalid_argument(
          fmt::format("the {} result holds {} values; the problem needs {} states x {} actions",
                      to_string(r.variant), r.theta.size(), n, m));
    }
    std::string suffix(to_string(r.variant));
    std::replace(suffix.begin(), suffix.end(), '-', '_');
    for (std::size_t s = 0; s < n; ++s) {
      for (std::size_t a = 0; a < m; ++a)
        column_major[row_of[s] + n * col_of[a]] = r.theta[s * m + a];
    }
    write(matrix(("theta_" + suffix).c_str(), n, m, column_major.data()), "theta_" + suffix);
    const double iterations = r.iterations, bound = r.error_bound();
    write(matrix(("iterations_" + suffix).c_str(), 1, 1, &iterations), "iterations_" + suffix);
    write(matrix(("bound_" + suffix).c_str(), 1, 1, &bound), "bound_" + suffix);
    write(matrix(("deltas_" + suffix).c_str(), 1, r.deltas.size(), r.deltas.data()),
          "deltas_" + suffix);
  }
  // matio does not report every failed fwrite (a full disk cut a file to a third with no error):
  // the close is checked, and the file read back whole, every variable in the order written.
  if (Mat_Close(mat.release()) != 0) throw fail("closing it failed");
  std::unique_ptr<mat_t, MatCloser> back(Mat_Open(file.c_str(), MAT_ACC_RDONLY));
  if (!back) throw fail("it cannot be opened again to check it");
  for (const std::string& name : written) {
    const Var v(Mat_VarReadNext(back.get()));
    if (!v || v->name == nullptr || name != v->name) {
      throw fail(fmt::format("reading it back, the variable {} is {}", name,
                             v ? "not where it was written" : "missing or cut short"));
    }
  }
}

}  // namespace fuzzyq

// SPDX-License-Identifier: MIT
#include "fuzzyq/table_files.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <tbb/parallel_invoke.h>
#include <xxhash.h>

#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <type_traits>

#include "fuzzyq/atomic_file.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/npy.hpp"
#include "fuzzyq/verification.hpp"
#include "fuzzyq/version.hpp"
#include "problem_identity.hpp"

namespace fuzzyq {

namespace {
// XXH3 64 of an array's data, as 16 hex digits: about 20 bytes a cycle, where FNV-1a's byte at a
// time made the checksum of a large table cost more than reading it.
template <class T>
std::string array_hash(const std::vector<T>& v) {
  return fmt::format("{:016x}", XXH3_64bits(v.data(), v.size() * sizeof(T)));
}

template <class T>
void write_array(const std::filesystem::path& dir, const char* name, const std::vector<T>& v,
                 nlohmann::json& files, nlohmann::json& hashes) {
  write_npy_vector<T>(dir / fmt::format("{}.npy", name), v);
  files[name] = fmt::format("{}.npy", name);
  hashes[name] = array_hash(v);
}
}  // namespace

void write_table(const std::filesystem::path& target, const Problem& problem,
                 const CompiledModel& model, std::string_view extra_json) {
  replace_directory(
      target,
      [](const std::filesystem::path& d) { return std::filesystem::exists(d / "table.json"); },
      [&](const std::filesystem::path& dir) {
        write_table_files(dir, problem, model, extra_json);
      });
}

void write_table_files(const std::filesystem::path& dir, const Problem& problem,
                       const CompiledModel& model, std::string_view extra_json) {
  nlohmann::json doc = detail::problem_identity(problem);
  doc["format"] = kTableFormat;
  doc["format_version"] = kTableFormatVersion;
  doc["library_version"] = version();
  doc["layout"] = std::string(to_string(model.layout()));
  doc["rows"] = model.rows();
  doc["states"] = model.states();
  doc["bytes"] = model.bytes();
  // A stochastic model's disturbance nodes per row (its arrays are the sub-rows'); 1 otherwise.
  doc["samples"] = model.samples();
  detail::merge_json(doc, extra_json);
  std::filesystem::create_directories(dir);
  nlohmann::json files = nlohmann::json::object(), hashes = nlohmann::json::object();
  const auto write_stencil = [&](const StencilTable& t) {
    write_array(dir, "strides", t.strides(), files, hashes);
    write_array(dir, "base", t.base(), files, hashes);
    write_array(dir, "frac", t.frac(), files, hashes);
    write_array(dir, "terminal", t.terminal(), files, hashes);
    write_array(dir, "wrap_strides", t.wrap_strides(), files, hashes);
    write_array(dir, "wrap", t.wrap(), files, hashes);
    write_array(dir, "reward", t.reward(), files, hashes);
  };
  std::visit(
      [&](const auto& t) {
        using Table = std::decay_t<decltype(t)>;
        if constexpr (std::is_same_v<Table, StochasticTable>) {
          write_stencil(t.sub_rows());
          write_array(dir, "probability", t.probability(), files, hashes);
        } else if constexpr (std::is_same_v<Table, StencilTable>) {
          write_stencil(t);
        } else {
          write_array(dir, "row_ptr", t.row_ptr(), files, hashes);
          write_array(dir, "col", t.col(), files, hashes);
          write_array(dir, "weight", t.weight(), files, hashes);
          write_array(dir, "terminal", t.terminal(), files, hashes);
          write_array(dir, "reward", t.reward(), files, hashes);
        }
      },
      model.table());
  doc["files"] = files;
  doc["xxh3"] = hashes;  // of each array's data, checked when it is read back
  doc["content_fnv1a"] = detail::content_hash(doc, "content_fnv1a");
  // table.json last: a directory without it is not a table.
  detail::write_json_file((dir / "table.json").string(), doc);
}

namespace {

// What a stencil table's grid arrays must be, derived from the partition and compared, never
// believed: strides of 0 would solve another model and call it converged. The strides are the
// grid's (last dimension fastest), the wrap strides -(n - 1) strides where any dimension is
// periodic, and every row's lower corner a center whose upper neighbour exists in each dimension,
// or, on a periodic one, the last center exactly when the row's seam bit says so.
void check_against_grid(const StencilTable& t, const ProductPartition& part) {
  const std::size_t d = part.dims();
  if (t.dims() != d) {
    throw std::invalid_argument(
        fmt::format("the table has {} dimensions, the problem {}", t.dims(), d));
  }
  bool periodic = false;
  for (std::size_t k = 0; k < d; ++k) {
    const auto want = static_cast<std::int64_t>(part.stride(k));
    if (t.strides()[k] != want) {
      throw std::invalid_argument(
          fmt::format("strides[{}] is {}; the problem's grid has {}", k, t.strides()[k], want));
    }
    periodic = periodic || part.dim(k).is_periodic();
  }
  if (t.wrap_strides().size() != (periodic ? d : 0)) {
    throw std::invalid_argument(fmt::format("{} wrap strides for a grid that needs {}",
                                            t.wrap_strides().size(), periodic ? d : 0));
  }
  for (std::size_t k = 0; periodic && k < d; ++k) {
    const auto want = -static_cast<std::int64_t>(part.dim(k).size() - 1) * t.strides()[k];
    if (t.wrap_strides()[k] != want) {
      throw std::invalid_argument(fmt::format("wrap_strides[{}] is {}; the problem's grid has {}",
                                              k, t.wrap_strides()[k], want));
    }
  }
  const kernels::StencilView v = t.view();
  const std::size_t rows = v.base.size();
  for (std::size_t r = 0; r < rows; ++r) {
    auto rest = static_cast<std::size_t>(v.base[r]);
    const unsigned mask = v.wrap.empty() ? 0u : v.wrap[r];
    for (std::size_t k = 0; k < d; ++k) {
      const std::size_t stride = part.stride(k), n = part.dim(k).size();
      const std::size_t i = rest / stride;
      rest %= stride;
      const bool seam = ((mask >> k) & 1u) != 0;
      const bool ok = part.dim(k).is_periodic() ? (i < n - 1 && !seam) || (i == n - 1 && seam)
                                                : i < n - 1 && !seam;
      if (!ok) {
        throw std::invalid_argument(fmt::format(
            "row {}: base state {} has center {} of {} in dimension {}{}, which is no cell's lower "
            "corner there",
            r, v.base[r], i, n, k, seam ? " with the seam bit set" : ""));
      }
    }
  }
}

}  // namespace

namespace {

// Runs each read (an array's file and its checksum) as a task of its own, in oneTBB's arena: a
// read is mostly a fresh buffer faulted in and filled, and one after another they left a core
// idle. The first exception thrown is the one that propagates (oneTBB rethrows it as it was
// thrown), so with two arrays damaged either may be the one named.
template <class... Reads>
void read_side_by_side(const Reads&... reads) {
  tbb::parallel_invoke(reads...);
}

CompiledModel read_table_arrays(const std::filesystem::path& dir, const Problem& problem) {
  const std::string file = (dir / "table.json").string();
  const auto bad = [&](const std::string& what) {
    return InputError(fmt::format("table '{}': {}", file, what));
  };
  const nlohmann::json doc = detail::read_json_file(file);
  if (!doc.is_object() || !doc.contains("format") || doc.at("format") != kTableFormat ||
      !doc.contains("format_version") || doc.at("format_version") != kTableFormatVersion) {
    const std::string found = doc.is_object() && doc.contains("format_version")
                                  ? doc.at("format_version").dump()
                                  : std::string("none");
    throw bad(fmt::format("not a '{}' of version {} (its format_version: {}; compile it again)",
                          kTableFormat, kTableFormatVersion, found));
  }
  if (!doc.contains("content_fnv1a") ||
      doc.at("content_fnv1a") != detail::content_hash(doc, "content_fnv1a")) {
    throw bad(
        "its content does not match its checksum content_fnv1a: table.json was edited or "
        "damaged, and none of its values is believed (compile again)");
  }
  detail::check_identity(doc, problem, file);
  try {
    // Each array, checked against the checksum table.json records for it.
    const auto checked = [&](const char* name, auto v) {
      if (array_hash(v) != doc.at("xxh3").at(name).template get<std::string>()) {
        throw bad(
            fmt::format("array '{}' does not match its checksum: its file was edited, "
                        "damaged or replaced",
                        name));
      }
      return v;
    };
    const auto path = [&](const char* name) {
      const std::string f = doc.at("files").at(name).get<std::string>();
      if (f.empty() || f.find('/') != std::string::npos || f == "." || f == "..") {
        throw bad(
            fmt::format("file '{}' of array '{}' is not a file name inside the table", f, name));
      }
      return dir / f;
    };
    const Layout layout = parse_layout(doc.at("layout").get<std::string>());
    const std::size_t states = problem.partition.size(), actions = problem.actions.size();
    // Written by every version that stores stochastic tables; a table without it has 1.
    const std::size_t samples = doc.contains("samples") ? doc.at("samples").get<std::size_t>() : 1;
    if (samples == 0 || (samples > 1 && layout != Layout::stencil)) {
      throw bad(
          fmt::format("samples = {} with layout {}: a stochastic table's sub-rows are a "
                      "stencil's, of at least 1 node",
                      samples, to_string(layout)));
    }
    const GridShape shape = grid_shape(problem);
    switch (layout) {
      case Layout::csr:
      case Layout::csr_float: {
        std::vector<std::uint64_t> row_ptr;
        std::vector<std::int32_t> col;
        std::vector<double> weight, reward;
        std::vector<float> weight_float;
        std::vector<std::uint8_t> terminal;
        read_side_by_side(
            [&] { row_ptr = checked("row_ptr", read_npy_vector<std::uint64_t>(path("row_ptr"))); },
            [&] { col = checked("col", read_npy_vector<std::int32_t>(path("col"))); },
            [&] {
              if (layout == Layout::csr) {
                weight = checked("weight", read_npy_vector<double>(path("weight")));
              } else {
                weight_float = checked("weight", read_npy_vector<float>(path("weight")));
              }
            },
            [&] { reward = checked("reward", read_npy_vector<double>(path("reward"))); },
            [&] {
              terminal = checked("terminal", read_npy_vector<std::uint8_t>(path("terminal")));
            });
        if (layout == Layout::csr) {
          return CompiledModel(
              TransitionTable(states, actions, std::move(row_ptr), std::move(col),
                              std::move(weight), std::move(reward), std::move(terminal)),
              shape);
        }
        return CompiledModel(
            TransitionTableFloat(states, actions, std::move(row_ptr), std::move(col),
                                 std::move(weight_float), std::move(reward), std::move(terminal)),
            shape);
      }
      case Layout::stencil:
        break;
    }
    std::vector<std::int64_t> strides, wrap_strides;
    std::vector<std::int32_t> base;
    std::vector<double> frac, reward, probability;
    std::vector<std::uint8_t> terminal, wrap;
    read_side_by_side(
        [&] { strides = checked("strides", read_npy_vector<std::int64_t>(path("strides"))); },
        [&] { base = checked("base", read_npy_vector<std::int32_t>(path("base"))); },
        [&] { frac = checked("frac", read_npy_vector<double>(path("frac"))); },
        [&] { reward = checked("reward", read_npy_vector<double>(path("reward"))); },
        [&] { terminal = checked("terminal", read_npy_vector<std::uint8_t>(path("terminal"))); },
        [&] {
          wrap_strides =
              checked("wrap_strides", read_npy_vector<std::int64_t>(path("wrap_strides")));
          wrap = checked("wrap", read_npy_vector<std::uint8_t>(path("wrap")));
          if (samples > 1) {
            probability = checked("probability", read_npy_vector<double>(path("probability")));
          }
        });
    StencilTable table(states, actions * samples, std::move(strides), std::move(base),
                       std::move(frac), std::move(reward), std::move(terminal),
                       std::move(wrap_strides), std::move(wrap));
    check_against_grid(table, problem.partition);
    if (samples > 1) {
      return CompiledModel(StochasticTable(actions, std::move(table), std::move(probability)),
                           shape);
    }
    return CompiledModel(std::move(table), shape);
  } catch (const nlohmann::json::exception& e) {
    throw bad(fmt::format("a field is missing or of the wrong type ({})", e.what()));
  } catch (const std::invalid_argument& e) {
    if (std::string_view(e.what()).starts_with("table '")) throw;
    throw bad(e.what());
  } catch (const IoError& e) {
    throw IoError(e.what());
  } catch (const std::runtime_error& e) {
    throw bad(e.what());
  }
}

}  // namespace

CompiledModel read_table(const std::filesystem::path& dir, const Problem& problem,
                         std::optional<std::size_t> check_rows, int threads,
                         TableVerdict* verdict) {
  CompiledModel model = read_table_arrays(dir, problem);
  const std::size_t rows = check_rows.value_or(table_sample_rows(model.rows()));
  const TableVerdict v = verify_table(problem, model, rows, std::random_device{}(), threads);
  if (verdict) *verdict = v;
  spdlog::debug("table '{}': {} of {} rows recompiled from the model and equal ({:.3f} s)",
                dir.string(), v.rows_checked, v.rows, v.seconds);
  return model;
}

}  // namespace fuzzyq

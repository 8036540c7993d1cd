// SPDX-License-Identifier: MIT
// A result's figure data (the library's figure_data, plot-data.json's text) and its drawing by the
// library's draw_figures, which runs the same script as `fuzzyq plot`; fuzzyq/plot.py wraps both.
#include <fmt/format.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/figures.hpp"
#include "fuzzyq/memory.hpp"
#include "states_array.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace fuzzyq::python {

void bind_figures(py::module_& m) {
  m.def(
      "_figure_data",
      [](const std::shared_ptr<ResultHandle>& h, std::size_t samples,
         const std::optional<std::size_t>& x_axis, const std::optional<std::size_t>& y_axis,
         const std::optional<py::object>& at, const std::optional<py::object>& starts,
         double seconds) {
        const Problem& p = h->problem->problem;
        FigureOptions fo;
        fo.samples = samples;
        fo.x_axis = x_axis;
        fo.y_axis = y_axis;
        fo.seconds = seconds;
        fo.gamma = h->result.options.gamma;
        fo.variant = std::string(to_string(h->result.variant));
        const std::size_t d = p.partition.dims();
        if (at) {
          const StatesArray a = states_of(*at, d, "at").first;
          fo.at.assign(a.data(), a.data() + d);
        }
        if (starts) {
          const StatesArray s = states_of(*starts, d, "starts").first;
          for (py::ssize_t i = 0; i < s.shape(0); ++i)
            fo.starts.emplace_back(s.data(i), s.data(i) + d);
        }
        const std::size_t bytes = figure_data_bytes(p, fo);
        const std::size_t available = available_memory_bytes();
        if (bytes > available) {
          throw ResourceError(fmt::format(
              "the figure data of {0} x {0} policy samples needs about {1:.0f} MiB, more than "
              "the {2:.0f} MiB available: ask for fewer samples",
              samples, static_cast<double>(bytes) / 1048576.0,
              static_cast<double>(available) / 1048576.0));
        }
        const py::gil_scoped_release unlocked;  // a model written in Python takes it per call
        return figure_data(p, h->result.theta, {h->result}, fo);
      },
      "result"_a, "samples"_a, "x_axis"_a, "y_axis"_a, "at"_a, "starts"_a, "seconds"_a);
  m.def(
      "_draw_figures",
      [](const std::filesystem::path& out, const std::string& data, const std::string& formats,
         const std::string& python, const std::filesystem::path& script) {
        check_formats(formats);
        DrawOptions draw;
        draw.python = python;
        draw.script = script;
        draw.formats = formats;
        const py::gil_scoped_release unlocked;
        draw_figures(out, data, draw);
      },
      "out"_a, "data"_a, "formats"_a, "python"_a, "script"_a);
}

}  // namespace fuzzyq::python

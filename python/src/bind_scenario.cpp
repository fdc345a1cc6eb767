// SPDX-License-Identifier: MIT
// Scenario: loading, parsing, the model on first use, dispersed starts.
#include "core.hpp"

namespace ltsg::python {
namespace {

ScenarioPtr LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  config::Scenario s;
  {
    py::gil_scoped_release release;
    s = io::LoadScenario(path, overrides);
  }
  return std::make_shared<ScenarioHandle>(std::move(s));
}

ScenarioPtr ParseScenario(const std::string& text,
                          const std::string& source,
                          const std::vector<std::string>& overrides) {
  return std::make_shared<ScenarioHandle>(config::ParseScenario(text, source, overrides));
}

}  // namespace

void BindScenario(py::module_& m) {
  py::class_<ScenarioHandle, ScenarioPtr>(m, "Scenario")
      .def_property_readonly("name", [](ScenarioHandle& s) { return s.scenario().name; })
      .def_property_readonly("source", [](ScenarioHandle& s) { return s.scenario().source; })
      .def_property_readonly("description",
                             [](ScenarioHandle& s) { return s.scenario().description; })
      .def_property_readonly("hash", [](ScenarioHandle& s) { return s.scenario().hash; })
      .def_property_readonly("resolved_toml",
                             [](ScenarioHandle& s) { return s.scenario().resolved_toml; })
      .def_property_readonly("dt_s",
                             [](ScenarioHandle& s) { return s.scenario().closed_loop.dt_s; })
      .def_property_readonly("update_period_s",
                             [](ScenarioHandle& s) { return s.scenario().update_period_s; })
      .def_property_readonly("model_built", &ScenarioHandle::model_built)
      .def_property_readonly("default_models_dir",
                             [](ScenarioHandle& s) { return run::DefaultModelDir(s.scenario()); })
      .def(
          "deputy_start",
          [](ScenarioHandle& s, std::uint64_t seed, std::optional<std::uint64_t> run_index) {
            State x;
            {
              py::gil_scoped_release release;
              x = run::StartOf(s.scenario(), s.model().model(), seed, run_index).deputy_eci;
            }
            return StateArray(x);
          },
          py::arg("seed"), py::arg("run_index"))
      .def("build_model", [](ScenarioHandle& s) {
        py::gil_scoped_release release;
        s.model();
      });
  m.def("load_scenario", &LoadScenario, py::arg("path"), py::arg("overrides"));
  m.def("path_component", &run::PathComponent, py::arg("name"),
        "A scenario name as one path component of a default output (run/output_path.hpp)");
  m.def("parse_scenario", &ParseScenario, py::arg("text"), py::arg("source"), py::arg("overrides"));

  m.def("load_scenario", &LoadScenario, py::arg("path"), py::arg("overrides"));
  m.def("path_component", &run::PathComponent, py::arg("name"),
        "A scenario name as one path component of a default output (run/output_path.hpp)");
  m.def("parse_scenario", &ParseScenario, py::arg("text"), py::arg("source"), py::arg("overrides"));
}

}  // namespace ltsg::python

// SPDX-License-Identifier: MIT
// Mission and simulate(): flown missions, their summary, trajectory and updates.
#include "core.hpp"

namespace ltsg::python {
namespace {

// One flown mission: the result stays in C++; Python reads the summary (summary.json's text,
// identical to the CLI's) and the histories as numpy arrays.
struct Mission {
  ScenarioPtr scenario;
  run::FlownMission flown;

  std::string summary_json() const {
    return io::MissionSummaryJson(scenario->scenario(), flown.label, flown.result);
  }

  py::dict trajectory() const {
    return TableDict(record::TableOf(flown.result.trajectory),
                     scenario->scenario().closed_loop.mu_km3_s2);
  }

  std::string oem_text() const {
    return io::OemText(scenario->scenario(), flown.label.governor,
                       record::TableOf(flown.result.trajectory));
  }

  py::dict updates() const {
    const auto& u = flown.result.updates;
    const std::size_t n = u.size();
    py::dict d;
    auto col = [&](auto get) {
      return Rows(n, 1, [&](std::size_t i, double* o) { o[0] = static_cast<double>(get(u[i])); });
    };
    using U = governor::UpdateSummary;
    const double dt = scenario->scenario().closed_loop.dt_s;
    d["t_s"] = col([&](const U& s) { return static_cast<double>(s.step) * dt; });
    d["step"] = col([](const U& s) { return s.step; });
    d["t_back_s"] = col([](const U& s) { return s.t_back_s; });
    d["predictions"] = col([](const U& s) { return s.predictions; });
    d["steps"] = col([](const U& s) { return s.steps; });
    d["wall_time_s"] = col([](const U& s) { return s.time_s; });
    d["time_s"] = d["wall_time_s"];  // the name of ltsg 0.1 (one array, two keys)
    d["bisection"] = col([](const U& s) { return s.ran_bisection ? 1.0 : 0.0; });
    d["unverified"] = col([](const U& s) { return s.unverified ? 1.0 : 0.0; });
    py::list termination, learned;
    for (const U& s : u) {
      termination.append(governor::ToString(s.termination));
      learned.append(governor::ToString(s.learned));
    }
    d["termination"] = termination;
    d["learned"] = learned;
    return d;
  }
};

// simulate(): model built (once per Scenario) and missions flown without the GIL.
py::tuple Simulate(const ScenarioPtr& sc,
                   const std::vector<std::string>& governors,
                   const std::string& models_dir,
                   std::uint64_t seed,
                   std::optional<std::uint64_t> run_index,
                   bool record_trajectory,
                   const std::string& out) {
  std::vector<run::FlownMission> flown;
  double core_s = 0.0;
  {
    py::gil_scoped_release release;
    const auto t0 = Clock::now();
    // As `ltsg simulate --out`: the directory is this job's before anything flies, and is
    // replaced as a whole once every mission has flown.
    std::optional<run::OutputLock> lock;
    std::string base;
    if (!out.empty()) {
      base = run::ResolveOutput(out, "out", run::OutputShape::kDirectory);
      lock.emplace(base, "python ltsg.simulate(out=...)");
      if (!run::IsSimulateOutput(base))
        throw InputError(base, "out",
                         "holds other content than an ltsg simulate output (a campaign, or "
                         "files of yours); choose another out=");
    }
    run::SimulateOptions o;
    o.governors = governors;
    o.seed = seed;
    o.run_index = run_index;
    o.record_trajectory = record_trajectory;
    const learn::PredictorModel* pm = nullptr;
    if (std::find(governors.begin(), governors.end(), "ltsg") != governors.end())
      pm = &sc->predictor(models_dir);
    flown = run::Simulate(sc->scenario(), sc->model(), o, pm);
    if (!base.empty())
      run::WriteSimulateOutputs(base, sc->scenario(), seed, "python ltsg.simulate(out=...)", flown);
    core_s = Seconds(Clock::now() - t0);
  }
  py::list missions;
  for (auto& f : flown) missions.append(Mission{sc, std::move(f)});
  return py::make_tuple(missions, core_s);
}

}  // namespace

void BindMission(py::module_& m) {
  py::class_<Mission>(m, "Mission")
      .def_property_readonly("governor", [](const Mission& x) { return x.flown.label.governor; })
      .def_property_readonly("status",
                             [](const Mission& x) { return sim::ToString(x.flown.result.status); })
      .def_property_readonly("success", [](const Mission& x) { return x.flown.result.success; })
      .def("summary_json", &Mission::summary_json)
      .def("trajectory", &Mission::trajectory)
      .def("oem_text", &Mission::oem_text)
      .def("updates", &Mission::updates);
  m.def("simulate", &Simulate, py::arg("scenario"), py::arg("governors"), py::arg("models_dir"),
        py::arg("seed"), py::arg("run_index"), py::arg("record_trajectory"), py::arg("out"));
}

}  // namespace ltsg::python

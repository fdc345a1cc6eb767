// SPDX-License-Identifier: MIT
// Readers of io: run records, campaign summaries, results.h5 trajectories, datasets.
#include "core.hpp"

namespace ltsg::python {
namespace {

py::dict DatasetDict(const io::Dataset& d) {
  py::dict out;
  out["path"] = d.path;
  out["schema_version"] = d.schema_version;
  out["scenario_name"] = d.scenario_name;
  out["scenario_hash"] = d.scenario_hash;
  out["seed"] = d.seed;
  out["p_tsg_s"] = d.p_tsg_s;
  out["period_s"] = d.period_s;
  out["content_sha256"] = d.content_sha256;
  if (d.relabel) {  // schema 2 (docs/dataset.md): who flew the relabelled trajectories
    py::dict r;
    r["model_name"] = d.relabel->model_name;
    r["model_sha256"] = d.relabel->model_sha256;
    r["rule"] = d.relabel->rule;
    r["round"] = d.relabel->round;
    out["relabel"] = r;
  } else {
    out["relabel"] = py::none();
  }
  auto vec = [](const auto& v) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
    std::copy(v.begin(), v.end(), a.mutable_data());
    return a;
  };
  auto states = [](const std::vector<State>& v) {
    return Rows(v.size(), 6, [&](std::size_t i, double* o) {
      for (int j = 0; j < 6; ++j) o[j] = v[i][j];
    });
  };
  out["trajectory_index"] = vec(d.trajectory_index);
  out["split"] = vec(d.split);
  out["success"] = vec(d.success);
  out["initial_deputy_eci"] = states(d.initial_deputy_eci);
  out["offset"] = vec(d.offset);
  out["time_s"] = vec(d.time_s);
  out["t_back_s"] = vec(d.t_back_s);
  out["distance_km"] = vec(d.distance_km);
  out["phase_s"] = vec(d.phase_s);
  out["t_back_prev_s"] = d.relabel ? py::object(vec(d.t_back_prev_s)) : py::object(py::none());
  out["chief_eci"] = states(d.chief_eci);
  out["deputy_eci"] = states(d.deputy_eci);
  return out;
}

}  // namespace

void BindReaders(py::module_& m) {
  m.def(
      "read_run_records",
      [](const std::string& dir, const std::vector<std::string>& governors) {
        std::vector<std::string> texts;
        {
          py::gil_scoped_release release;
          for (const auto& r : io::ReadAllRecords(dir, governors))
            texts.push_back(io::RunRecordFileText(r));
        }
        return texts;
      },
      py::arg("dir"), py::arg("governors"));
  m.def(
      "read_campaign_summary",
      [](const std::string& path) {
        py::gil_scoped_release release;
        return io::CampaignSummaryJson(io::ReadCampaignSummary(path));
      },
      py::arg("path"));
  m.def(
      "read_results_trajectory",
      [](const std::string& path, const std::string& governor, std::uint64_t run_index) {
        record::TrajectoryTable t;
        double mu = 0.0;
        {
          py::gil_scoped_release release;
          const io::ResultsFile f(path);
          const long i = f.Find(governor, run_index);
          if (i < 0)
            throw InputError(path, "run " + std::to_string(run_index) + " (" + governor + ")",
                             "not in the runs table", ExitCode::kDataset);
          t = f.Trajectory(static_cast<std::size_t>(i));
          mu = f.info().mu_km3_s2;
        }
        return TableDict(t, mu);
      },
      py::arg("path"), py::arg("governor"), py::arg("run_index"));
  // The one table of trajectory column names (record::TrajectoryColumns()).
  m.def("trajectory_columns", [] {
    py::list out;
    for (const record::TrajectoryColumn& c : record::TrajectoryColumns())
      out.append(py::make_tuple(c.name, c.width, c.first, c.units, c.frame, c.description));
    return out;
  });
  m.def("csv_column_names", [] { return record::CsvColumnNames(); });
  m.def(
      "write_report",
      [](const std::string& dir, int max_rows, int max_runs, const std::string& python,
         const std::string& scripts_dir) {
        run::ReportOptions o;
        o.max_rows = max_rows;
        o.max_runs = max_runs;
        o.python = python;
        o.scripts_dir = scripts_dir;
        o.command = "python ltsg.report()";
        run::ReportFiles f;
        {
          py::gil_scoped_release release;
          f = run::WriteReport(dir, o);
        }
        py::dict d;
        d["markdown"] = f.markdown;
        d["html"] = f.html;
        d["figures"] = f.figures.empty() ? py::object(py::none()) : py::cast(f.figures);
        return d;
      },
      py::arg("dir"), py::arg("max_rows"), py::arg("max_runs"), py::arg("python"),
      py::arg("scripts_dir"));
  m.def(
      "read_dataset",
      [](const std::string& path) {
        io::Dataset d;
        {
          py::gil_scoped_release release;
          d = io::ReadDataset(path);
        }
        return DatasetDict(d);
      },
      py::arg("path"));
}

}  // namespace ltsg::python

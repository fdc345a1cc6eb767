// SPDX-License-Identifier: MIT
// The `ltsg._core` extension (docs/python.md): binds the run layer (run/simulate.hpp,
// run/campaign.hpp, run/governor_factory.hpp) and the readers of io. The pure-Python package
// beside it (python/ltsg/) gives the documented API; names here are its building blocks.
#include <Python.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "ltsg/build_info.hpp"
#include "ltsg/common/errors.hpp"
#include "ltsg/governor/shift_governor.hpp"
#include "ltsg/io/campaign_files.hpp"
#include "ltsg/io/campaign_summary.hpp"
#include "ltsg/io/dataset.hpp"
#include "ltsg/io/model_file.hpp"
#include "ltsg/io/output_path.hpp"
#include "ltsg/io/results.hpp"
#include "ltsg/io/results_file.hpp"
#include "ltsg/io/scenario_config.hpp"
#include "ltsg/run/campaign.hpp"
#include "ltsg/run/governor_factory.hpp"
#include "ltsg/run/simulate.hpp"
#include "ltsg/sim/mission.hpp"

namespace py = pybind11;

namespace ltsg::python {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// A loaded scenario and what is built from it on first use: the model and certificate (LEO
// about 0.25 s, Molniya about 2 s) and the predictor models by directory. Shared by every
// mission, campaign and governor made from the same Python Scenario; thread-safe.
class ScenarioHandle {
 public:
  explicit ScenarioHandle(io::Scenario s) : scenario_(std::move(s)) {}
  const io::Scenario& scenario() const { return scenario_; }

  const run::ScenarioModel& model() {
    std::lock_guard lock(mutex_);
    if (!model_) model_ = std::make_unique<run::ScenarioModel>(scenario_);
    return *model_;
  }
  bool model_built() {
    std::lock_guard lock(mutex_);
    return model_ != nullptr;
  }

  // The predictor model of "ltsg" from `dir` ("" = the scenario's default), read once.
  const learn::PredictorModel& predictor(const std::string& dir) {
    const std::string path = dir.empty() ? io::DefaultModelDir(scenario_) : dir;
    std::lock_guard lock(mutex_);
    auto it = predictors_.find(path);
    if (it == predictors_.end())
      it = predictors_.emplace(path, io::ReadModel(path, &scenario_)).first;
    return it->second;
  }

 private:
  io::Scenario scenario_;
  std::mutex mutex_;
  std::unique_ptr<run::ScenarioModel> model_;
  std::map<std::string, learn::PredictorModel> predictors_;
};
using ScenarioPtr = std::shared_ptr<ScenarioHandle>;

ScenarioPtr LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  io::Scenario s;
  {
    py::gil_scoped_release release;
    s = io::LoadScenario(path, overrides);
  }
  return std::make_shared<ScenarioHandle>(std::move(s));
}

ScenarioPtr ParseScenario(const std::string& text,
                          const std::string& source,
                          const std::vector<std::string>& overrides) {
  return std::make_shared<ScenarioHandle>(io::ParseScenario(text, source, overrides));
}

// A numpy array that owns a copy of `n` rows of `cols` doubles written by `fill(row, out)`.
template <typename Fill>
py::array_t<double> Rows(std::size_t n, std::size_t cols, Fill fill) {
  py::array_t<double> a(cols == 1 ? std::vector<py::ssize_t>{static_cast<py::ssize_t>(n)}
                                  : std::vector<py::ssize_t>{static_cast<py::ssize_t>(n),
                                                             static_cast<py::ssize_t>(cols)});
  double* p = a.mutable_data();
  for (std::size_t i = 0; i < n; ++i) fill(i, p + i * cols);
  return a;
}

py::array_t<double> StateArray(const State& x) {
  py::array_t<double> a(6);
  for (int i = 0; i < 6; ++i) a.mutable_data()[i] = x[i];
  return a;
}

State StateFrom(const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
                const char* what) {
  if (a.ndim() != 1 || a.shape(0) != 6)
    throw py::value_error(std::string(what) +
                          ": expected 6 values (ECI position km, velocity km/s)");
  State x;
  for (int i = 0; i < 6; ++i) x[i] = a.data()[i];
  return x;
}

// A state a governor decides on: NaN or infinite entries are refused, naming the entry (a
// governor fed NaN would return NaN thrust).
State FiniteState(const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
                  const char* what) {
  State x = StateFrom(a, what);
  for (int i = 0; i < 6; ++i)
    if (!std::isfinite(x[i]))
      throw InputError(
          what, "[" + std::to_string(i) + "]",
          "= " + std::to_string(x[i]) + ": not finite (ECI position km, velocity km/s)");
  return x;
}

// Latest mission time a step may name, s: the shift's arithmetic needs the time to about a
// microsecond, which a double keeps up to here (0.1 us at 1e9 s).
constexpr double kMaxStepTimeS = 1e9;

py::dict TableDict(const io::TrajectoryTable& t) {
  const std::size_t n = t.rows();
  py::dict d;
  auto cols = [&](int first, int width) {
    return Rows(n, static_cast<std::size_t>(width), [&](std::size_t i, double* o) {
      for (int j = 0; j < width; ++j) o[j] = t.row(i)[first + j];
    });
  };
  d["t_s"] = cols(0, 1);
  d["chief_eci"] = cols(1, 6);
  d["deputy_eci"] = cols(7, 6);
  d["virtual_target_eci"] = cols(13, 6);
  d["u_km_s2"] = cols(19, 3);
  d["t_back_s"] = cols(22, 1);
  d["h1"] = cols(23, 1);
  d["h2_km_s2"] = cols(24, 1);
  d["h3_km_s"] = cols(25, 1);
  return d;
}

// One flown mission: the result stays in C++; Python reads the summary (summary.json's text,
// identical to the CLI's) and the histories as numpy arrays.
struct Mission {
  ScenarioPtr scenario;
  run::FlownMission flown;

  std::string summary_json() const {
    return io::MissionSummaryJson(scenario->scenario(), flown.label, flown.result);
  }

  py::dict trajectory() const {
    const auto& t = flown.result.trajectory;
    const std::size_t n = t.size();
    py::dict d;
    d["t_s"] = Rows(n, 1, [&](std::size_t i, double* o) { o[0] = t[i].t_s; });
    auto state = [&](State sim::TrajectorySample::*m) {
      return Rows(n, 6, [&](std::size_t i, double* o) {
        for (int j = 0; j < 6; ++j) o[j] = (t[i].*m)[j];
      });
    };
    d["chief_eci"] = state(&sim::TrajectorySample::chief);
    d["deputy_eci"] = state(&sim::TrajectorySample::deputy);
    d["virtual_target_eci"] = state(&sim::TrajectorySample::virtual_target);
    d["u_km_s2"] = Rows(n, 3, [&](std::size_t i, double* o) {
      for (int j = 0; j < 3; ++j) o[j] = t[i].u_km_s2[j];
    });
    d["t_back_s"] = Rows(n, 1, [&](std::size_t i, double* o) { o[0] = t[i].t_back_s; });
    d["h1"] = Rows(n, 1, [&](std::size_t i, double* o) { o[0] = t[i].h.h1; });
    d["h2_km_s2"] = Rows(n, 1, [&](std::size_t i, double* o) { o[0] = t[i].h.h2; });
    d["h3_km_s"] = Rows(n, 1, [&](std::size_t i, double* o) { o[0] = t[i].h.h3; });
    return d;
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
    d["time_s"] = col([](const U& s) { return s.time_s; });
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

py::dict UpdateDict(const governor::UpdateSummary& s) {
  py::dict d;
  d["step"] = s.step;
  d["termination"] = governor::ToString(s.termination);
  d["t_back_prev_s"] = s.t_back_prev_s;
  d["t_back_s"] = s.t_back_s;
  d["ran_bisection"] = s.ran_bisection;
  d["iterations"] = s.iterations;
  d["predictions"] = s.predictions;
  d["steps"] = s.steps;
  d["accepted"] = s.accepted;
  d["certified"] = s.certified;
  d["extension_steps"] = s.extension_steps;
  d["budget_limited"] = s.budget_limited;
  d["unverified"] = s.unverified;
  d["predicted_violation_step"] =
      s.predicted_violation_step ? py::cast(*s.predicted_violation_step) : py::none();
  d["verified_until_step"] = s.verified_until_step ? py::cast(*s.verified_until_step) : py::none();
  d["learned"] = governor::ToString(s.learned);
  d["time_s"] = s.time_s;
  return d;
}

py::dict InitialDict(const governor::InitialShiftSummary& s) {
  py::dict d;
  d["feasible"] = s.feasible;
  d["t_back_s"] = s.t_back_s;
  d["closest_shift_s"] = s.closest_shift_s;
  d["closest_distance_km"] = s.closest_distance_km;
  d["predictions"] = s.predictions;
  d["steps"] = s.steps;
  d["learned"] = s.learned;
  d["docked"] = s.docked;
  d["unverified"] = s.unverified;
  d["message"] = s.message;
  d["time_s"] = s.time_s;
  return d;
}

// simulate(): model built (once per Scenario) and missions flown without the GIL.
py::tuple Simulate(const ScenarioPtr& sc,
                   const std::vector<std::string>& governors,
                   const std::string& models_dir,
                   std::uint64_t seed,
                   std::optional<std::uint64_t> run_index,
                   bool record_trajectory) {
  std::vector<run::FlownMission> flown;
  double core_s = 0.0;
  {
    py::gil_scoped_release release;
    const auto t0 = Clock::now();
    run::SimulateOptions o;
    o.governors = governors;
    o.seed = seed;
    o.run_index = run_index;
    o.record_trajectory = record_trajectory;
    const learn::PredictorModel* pm = nullptr;
    if (std::find(governors.begin(), governors.end(), "ltsg") != governors.end())
      pm = &sc->predictor(models_dir);
    flown = run::Simulate(sc->scenario(), sc->model(), o, pm);
    core_s = Seconds(Clock::now() - t0);
  }
  py::list missions;
  for (auto& f : flown) missions.append(Mission{sc, std::move(f)});
  return py::make_tuple(missions, core_s);
}

// campaign(): RunCampaign on a worker thread while this (the main) thread keeps the
// interpreter responsive: it forwards progress to the Python callback and checks for signals
// every 50 ms, so Ctrl-C stops scheduling runs, waits for the runs in flight (their records are
// written) and raises KeyboardInterrupt.
py::dict Campaign(const ScenarioPtr& sc,
                  const run::CampaignOptions& options,
                  const py::object& progress) {
  std::mutex mutex;
  std::condition_variable wake;
  std::deque<run::Progress> pending;
  bool finished = false;
  std::atomic<bool> cancel{false};
  run::CampaignResult result;
  std::exception_ptr error;

  std::thread worker;
  {
    py::gil_scoped_release release;
    worker = std::thread([&] {
      try {
        result = run::RunCampaign(
            sc->scenario(), options,
            [&](const run::Progress& p) {
              std::lock_guard lock(mutex);
              pending.push_back(p);
              wake.notify_one();
            },
            &cancel);
      } catch (...) {
        error = std::current_exception();
      }
      std::lock_guard lock(mutex);
      finished = true;
      wake.notify_one();
    });
  }
  std::optional<py::error_already_set> callback_error;
  for (;;) {
    std::deque<run::Progress> batch;
    bool done = false;
    {
      py::gil_scoped_release release;
      std::unique_lock lock(mutex);
      wake.wait_for(lock, std::chrono::milliseconds(50),
                    [&] { return finished || !pending.empty(); });
      batch.swap(pending);
      done = finished;
    }
    if (!callback_error && !progress.is_none()) {
      for (const run::Progress& p : batch) {
        try {
          progress(p.done, p.total, p.resumed, p.elapsed_s);
        } catch (py::error_already_set& e) {
          // The callback raised (KeyboardInterrupt included): stop the campaign, re-raise after.
          callback_error.emplace(std::move(e));
          cancel = true;
          break;
        }
      }
    }
    if (done) break;
    if (!callback_error && PyErr_CheckSignals() != 0) {
      callback_error.emplace();  // takes the pending KeyboardInterrupt (or a handler's error)
      cancel = true;
    }
  }
  {
    py::gil_scoped_release release;
    worker.join();
  }
  if (callback_error) throw std::move(*callback_error);
  if (error) std::rethrow_exception(error);
  py::dict d;
  d["complete"] = result.complete;
  d["interrupted"] = result.interrupted;
  d["done"] = result.done;
  d["total"] = result.total;
  d["out_dir"] = result.out_dir;
  return d;
}

// The governor in a user's loop: a TSG or L-TSG over the scenario's model, stepped by Python.
class Governor {
 public:
  Governor(ScenarioPtr sc, const std::string& kind, const std::string& models_dir)
      : sc_(std::move(sc)), kind_(kind) {
    run::CheckGovernorName(kind);
    const learn::PredictorModel* pm = nullptr;
    {
      py::gil_scoped_release release;
      if (kind == "ltsg") pm = &sc_->predictor(models_dir);
      model_ = &sc_->model();
    }
    instance_ =
        run::MakeGovernor(kind, sc_->scenario(), model_->model(), model_->certificate(), pm);
  }

  py::dict Initialize(long k, const State& x) {
    governor::InitialShiftSummary s;
    if (instance_.get() == nullptr) {
      s.feasible = true;
      s.message = "governor none: t_back = 0";
    } else {
      py::gil_scoped_release release;
      s = instance_.get()->Initialize(k, x);
    }
    initialized_ = true;
    return InitialDict(s);
  }

  py::dict Update(long k, const State& x) {
    if (!initialized_) throw py::value_error("Governor.update: call initialize(k, state) first");
    governor::UpdateSummary s;
    if (instance_.get() == nullptr) {
      s.step = k;
      s.termination = governor::UpdateSummary::Termination::kReachedZero;
    } else {
      py::gil_scoped_release release;
      s = instance_.get()->Update(k, x);
    }
    return UpdateDict(s);
  }

  double t_back_s() const { return instance_.get() ? instance_.get()->t_back_s() : 0.0; }
  bool finished() const { return instance_.get() == nullptr || instance_.get()->finished(); }
  const governor::ClosedLoopModel& model() const { return model_->model(); }
  const std::string& kind() const { return kind_; }

 private:
  ScenarioPtr sc_;
  std::string kind_;
  const run::ScenarioModel* model_ = nullptr;
  run::GovernorInstance instance_;
  bool initialized_ = false;
};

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

// Errors become the Python classes of ltsg.errors, with the file, key and reason as attributes.
// By value: the signature pybind11::register_exception_translator takes.
void TranslateErrors(std::exception_ptr p) {  // NOLINT(performance-unnecessary-value-param)
  try {
    if (p) std::rethrow_exception(p);
  } catch (const InputError& e) {
    const py::module_ errors = py::module_::import("ltsg.errors");
    const char* cls = e.code() == ExitCode::kModel     ? "ModelError"
                      : e.code() == ExitCode::kDataset ? "DatasetError"
                                                       : "InputError";
    const py::object exc =
        errors.attr(cls)(e.what(), e.file(), e.field(), e.reason(), static_cast<int>(e.code()));
    PyErr_SetObject(exc.get_type().ptr(), exc.ptr());
  } catch (const IoError& e) {
    const py::object exc = py::module_::import("ltsg.errors").attr("IoError")(e.what());
    PyErr_SetObject(exc.get_type().ptr(), exc.ptr());
  }
}

// A control step a governor is asked about: k >= 0, and its time within kMaxStepTimeS.
void CheckStep(const Governor& g, long k, const char* what) {
  const double t_s = static_cast<double>(k) * g.model().dt_s();
  if (k < 0 || t_s > kMaxStepTimeS)
    throw InputError(std::string(what) + ": k", std::to_string(k),
                     "must be a control step in [0, " +
                         std::to_string(static_cast<long>(kMaxStepTimeS / g.model().dt_s())) +
                         "] (mission time 0 to 1e9 s)");
}

}  // namespace
}  // namespace ltsg::python

PYBIND11_MODULE(_core, m) {
  using namespace ltsg;
  using namespace ltsg::python;
  m.doc() = "ltsg C++ core (use the ltsg package, docs/python.md)";
  m.attr("version") = kVersion;
  m.attr("git_commit") = GitCommit();
  py::register_exception_translator(&TranslateErrors);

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
                             [](ScenarioHandle& s) { return io::DefaultModelDir(s.scenario()); })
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
  m.def("path_component", &io::PathComponent, py::arg("name"),
        "A scenario name as one path component of a default output (io/output_path.hpp)");
  m.def("parse_scenario", &ParseScenario, py::arg("text"), py::arg("source"), py::arg("overrides"));

  py::class_<Mission>(m, "Mission")
      .def_property_readonly("governor", [](const Mission& x) { return x.flown.label.governor; })
      .def_property_readonly("status",
                             [](const Mission& x) { return sim::ToString(x.flown.result.status); })
      .def_property_readonly("success", [](const Mission& x) { return x.flown.result.success; })
      .def("summary_json", &Mission::summary_json)
      .def("trajectory", &Mission::trajectory)
      .def("updates", &Mission::updates);
  m.def("simulate", &Simulate, py::arg("scenario"), py::arg("governors"), py::arg("models_dir"),
        py::arg("seed"), py::arg("run_index"), py::arg("record_trajectory"));

  py::class_<run::CampaignOptions>(m, "CampaignOptions")
      .def(py::init<>())
      .def_readwrite("runs", &run::CampaignOptions::runs)
      .def_readwrite("governors", &run::CampaignOptions::governors)
      .def_readwrite("models_dir", &run::CampaignOptions::models_dir)
      .def_readwrite("jobs", &run::CampaignOptions::jobs)
      .def_readwrite("seed", &run::CampaignOptions::seed)
      .def_readwrite("out_dir", &run::CampaignOptions::out_dir)
      .def_readwrite("resume", &run::CampaignOptions::resume)
      .def_readwrite("command", &run::CampaignOptions::command)
      .def_property(
          "retain",
          [](const run::CampaignOptions& o) -> py::object {
            return o.retain ? py::cast(std::string(io::RetainName(*o.retain))) : py::none();
          },
          [](run::CampaignOptions& o, const std::optional<std::string>& name) {
            if (!name) {
              o.retain.reset();
              return;
            }
            const auto r = io::ParseRetain(*name);
            if (!r) throw InputError("retain", *name, "expected none, summary or full");
            o.retain = *r;
          })
      .def_property(
          "format",
          [](const run::CampaignOptions& o) -> py::object {
            return o.format ? py::cast(std::string(io::FormatName(*o.format))) : py::none();
          },
          [](run::CampaignOptions& o, const std::optional<std::string>& name) {
            o.format = name ? io::ParseFormat(*name) : std::nullopt;
            if (name && !o.format) throw InputError("format", *name, "expected h5 or csv");
          });
  m.def("campaign", &Campaign, py::arg("scenario"), py::arg("options"), py::arg("progress"));

  py::class_<Governor>(m, "Governor")
      .def(py::init<ScenarioPtr, const std::string&, const std::string&>(), py::arg("scenario"),
           py::arg("kind"), py::arg("models_dir"))
      .def_property_readonly("kind", &Governor::kind)
      .def(
          "initialize",
          [](Governor& g, long k,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& x) {
            CheckStep(g, k, "initialize");
            return g.Initialize(k, FiniteState(x, "initialize: state"));
          },
          py::arg("k"), py::arg("state"))
      .def(
          "update",
          [](Governor& g, long k,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& x) {
            CheckStep(g, k, "update");
            // A non-finite state is flagged unverified, not raised (a flight loop's NaN
            // estimate: shift_governor.hpp); initialize and control refuse it.
            return g.Update(k, StateFrom(x, "update: state"));
          },
          py::arg("k"), py::arg("state"))
      .def_property_readonly("t_back_s", &Governor::t_back_s)
      .def_property_readonly("finished", &Governor::finished)
      .def_property_readonly("dt_s", [](const Governor& g) { return g.model().dt_s(); })
      .def_property_readonly("period_s", [](const Governor& g) { return g.model().period_s(); })
      .def_property_readonly("mu_km3_s2",
                             [](const Governor& g) { return g.model().options().mu_km3_s2; })
      .def(
          "control",
          [](const Governor& g, long k,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& x) {
            CheckStep(g, k, "control");
            const Vector3 u = g.model().Control(k, FiniteState(x, "control: state"), g.t_back_s());
            py::array_t<double> a(3);
            for (int i = 0; i < 3; ++i) a.mutable_data()[i] = u[i];
            return a;
          },
          py::arg("k"), py::arg("state"))
      .def(
          "chief", [](const Governor& g, long k) { return StateArray(g.model().ChiefAt(k)); },
          py::arg("k"))
      .def(
          "virtual_target",
          [](const Governor& g, long k) {
            GainMatrix K;
            return StateArray(g.model().VirtualTarget(k, g.t_back_s(), &K));
          },
          py::arg("k"))
      .def(
          "propagate",
          [](const Governor& g,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& x,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& u) {
            if (u.ndim() != 1 || u.shape(0) != 3)
              throw py::value_error("propagate: u: expected 3 values, km/s^2");
            const Vector3 uu(u.data()[0], u.data()[1], u.data()[2]);
            return StateArray(g.model().Propagate(StateFrom(x, "propagate: state"), uu));
          },
          py::arg("state"), py::arg("u"))
      .def(
          "constraints",
          [](const Governor& g, long k,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& x,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& u) {
            if (u.ndim() != 1 || u.shape(0) != 3)
              throw py::value_error("constraints: u: expected 3 values, km/s^2");
            const Vector3 uu(u.data()[0], u.data()[1], u.data()[2]);
            const auto h = g.model().constraints().Evaluate(g.model().ChiefAt(k),
                                                            StateFrom(x, "constraints: state"), uu);
            return py::make_tuple(h.h1, h.h2, h.h3);
          },
          py::arg("k"), py::arg("state"), py::arg("u"));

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
        io::TrajectoryTable t;
        {
          py::gil_scoped_release release;
          const io::ResultsFile f(path);
          const long i = f.Find(governor, run_index);
          if (i < 0)
            throw InputError(path, "run " + std::to_string(run_index) + " (" + governor + ")",
                             "not in the runs table", ExitCode::kDataset);
          t = f.Trajectory(static_cast<std::size_t>(i));
        }
        return TableDict(t);
      },
      py::arg("path"), py::arg("governor"), py::arg("run_index"));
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

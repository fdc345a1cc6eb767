// SPDX-License-Identifier: MIT
// What the bindings of `ltsg._core` share (docs/python.md): the scenario handle, numpy
// conversions, the trajectory dicts (record::TrajectoryColumns()) and the error translator. Each
// bind_*.cpp binds one concept; module.cpp puts them together.
#pragma once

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
#include "ltsg/io/config_files.hpp"
#include "ltsg/io/dataset.hpp"
#include "ltsg/io/model_file.hpp"
#include "ltsg/io/oem.hpp"
#include "ltsg/io/results.hpp"
#include "ltsg/io/results_file.hpp"
#include "ltsg/run/campaign.hpp"
#include "ltsg/run/governor_factory.hpp"
#include "ltsg/run/output_lock.hpp"
#include "ltsg/run/output_path.hpp"
#include "ltsg/run/report_writer.hpp"
#include "ltsg/run/scenario_options.hpp"
#include "ltsg/run/simulate.hpp"
#include "ltsg/sim/mission.hpp"

namespace py = pybind11;

namespace ltsg::python {

using Clock = std::chrono::steady_clock;
inline double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// A loaded scenario and what is built from it on first use: the model and certificate (LEO
// about 0.25 s, Molniya about 2 s) and the predictor models by directory. Shared by every
// mission, campaign and governor made from the same Python Scenario; thread-safe.
class ScenarioHandle {
 public:
  explicit ScenarioHandle(config::Scenario s) : scenario_(std::move(s)) {}
  const config::Scenario& scenario() const { return scenario_; }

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
    const std::string path = dir.empty() ? run::DefaultModelDir(scenario_) : dir;
    std::lock_guard lock(mutex_);
    auto it = predictors_.find(path);
    if (it == predictors_.end())
      it = predictors_.emplace(path, io::ReadModel(path, &scenario_)).first;
    return it->second;
  }

 private:
  config::Scenario scenario_;
  std::mutex mutex_;
  std::unique_ptr<run::ScenarioModel> model_;
  std::map<std::string, learn::PredictorModel> predictors_;
};
using ScenarioPtr = std::shared_ptr<ScenarioHandle>;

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

inline py::array_t<double> StateArray(const State& x) {
  py::array_t<double> a(6);
  for (int i = 0; i < 6; ++i) a.mutable_data()[i] = x[i];
  return a;
}

inline State StateFrom(const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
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
inline State FiniteState(const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
                         const char* what) {
  State x = StateFrom(a, what);
  for (int i = 0; i < 6; ++i)
    if (!std::isfinite(x[i]))
      throw InputError(
          what, "[" + std::to_string(i) + "]",
          "= " + std::to_string(x[i]) + ": not finite (ECI position km, velocity km/s)");
  return x;
}

/// The trajectory arrays of a table, named as results.h5 names them (record::TrajectoryColumns();
/// "virtual_target_eci" is kept as a second key of "target_eci"), the derived VNB arrays, and the
/// same relative state in the rotating LVLH frame (rel_position_lvlh_km, rel_velocity_lvlh_km_s).
py::dict TableDict(const record::TrajectoryTable& t, double mu_km3_s2);
py::dict UpdateDict(const governor::UpdateSummary& s);
py::dict InitialDict(const governor::InitialShiftSummary& s);
/// Errors become the Python classes of ltsg.errors.
void TranslateErrors(std::exception_ptr p);

void BindScenario(py::module_& m);
void BindFrames(py::module_& m);
void BindMission(py::module_& m);
void BindCampaign(py::module_& m);
void BindGovernor(py::module_& m);
void BindReaders(py::module_& m);

}  // namespace ltsg::python

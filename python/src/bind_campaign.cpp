// SPDX-License-Identifier: MIT
// campaign(): a Monte Carlo campaign on a worker thread, progress and Ctrl-C in Python.
#include "core.hpp"

namespace ltsg::python {
namespace {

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

}  // namespace

void BindCampaign(py::module_& m) {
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
            return o.retain ? py::cast(std::string(run::RetainName(*o.retain))) : py::none();
          },
          [](run::CampaignOptions& o, const std::optional<std::string>& name) {
            if (!name) {
              o.retain.reset();
              return;
            }
            const auto r = run::ParseRetain(*name);
            if (!r) throw InputError("retain", *name, "expected none, summary or full");
            o.retain = *r;
          })
      .def_property(
          "format",
          [](const run::CampaignOptions& o) -> py::object {
            return o.format ? py::cast(std::string(run::FormatName(*o.format))) : py::none();
          },
          [](run::CampaignOptions& o, const std::optional<std::string>& name) {
            o.format = name ? run::ParseFormat(*name) : std::nullopt;
            if (name && !o.format) throw InputError("format", *name, "expected h5 or csv");
          });
  m.def("campaign", &Campaign, py::arg("scenario"), py::arg("options"), py::arg("progress"));
}

}  // namespace ltsg::python

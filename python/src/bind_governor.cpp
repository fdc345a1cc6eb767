// SPDX-License-Identifier: MIT
// Governor: a TSG or L-TSG stepped by the user's own loop.
#include "core.hpp"

namespace ltsg::python {
namespace {

// Latest mission time a step may name, s: the shift's arithmetic needs the time to about a
// microsecond, which a double keeps up to here (0.1 us at 1e9 s).
constexpr double kMaxStepTimeS = 1e9;

// The governor in a user's loop: a TSG or L-TSG over the scenario's model, stepped by Python.
class Governor {
 public:
  Governor(ScenarioPtr sc, const std::string& kind, const std::string& models_dir)
      : sc_(std::move(sc)), kind_(kind) {
    run::CheckGovernorName(kind);
    if (kind == "mpc")
      throw py::value_error(
          "Governor steps a time-shift governor (tsg, ltsg, none); the MPC peer commands the "
          "thrust itself: fly it with simulate(..., governor='mpc') or campaign()");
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

void BindGovernor(py::module_& m) {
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
}

}  // namespace ltsg::python

// SPDX-License-Identifier: MIT
#include "core.hpp"

namespace ltsg::python {

py::dict TableDict(const record::TrajectoryTable& t, double mu_km3_s2) {
  const std::size_t n = t.rows();
  py::dict d;
  std::vector<State> vnb(n), lvlh(n);
  for (std::size_t i = 0; i < n; ++i) {
    vnb[i] = record::RelativeVnbOfRow(t.row(i), mu_km3_s2);
    lvlh[i] = record::RelativeLvlhOfRow(t.row(i));
  }
  const auto part = [&](const std::vector<State>& s, int first) {
    return Rows(n, 3, [&](std::size_t i, double* o) {
      for (int k = 0; k < 3; ++k) o[k] = record::Canonical(s[i][first + k]);
    });
  };
  d["rel_position_lvlh_km"] = part(lvlh, 0);
  d["rel_velocity_lvlh_km_s"] = part(lvlh, 3);
  for (const record::TrajectoryColumn& c : record::TrajectoryColumns()) {
    if (c.first < 0) {  // derived: the rotating VNB frame
      d[c.name] = part(vnb, c.first == -1 ? 0 : 3);
      continue;
    }
    d[c.name] = Rows(n, static_cast<std::size_t>(c.width), [&](std::size_t i, double* o) {
      for (int j = 0; j < c.width; ++j) o[j] = t.row(i)[c.first + j];
    });
  }
  d["virtual_target_eci"] = d["target_eci"];  // the name of ltsg 0.1 (one array, two keys)
  return d;
}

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

}  // namespace ltsg::python

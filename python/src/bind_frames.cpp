// SPDX-License-Identifier: MIT
// ltsg.frames (docs/units_and_frames.md): the Chief's rotating VNB and LVLH frames, orbital
// elements, and calendar time tags, the same functions the scenario loader and the OEM writer
// use.
#include "core.hpp"
#include "ltsg/astro/epoch.hpp"
#include "ltsg/astro/frames.hpp"
#include "ltsg/astro/orbital_elements.hpp"

namespace ltsg::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Rows of 6 values: (6,) is one state, (n, 6) n states; `b` may be one state for every row.
std::size_t StateRows(const Array& a, const char* what) {
  if (a.ndim() == 1 && a.shape(0) == 6) return 1;
  if (a.ndim() == 2 && a.shape(1) == 6) return static_cast<std::size_t>(a.shape(0));
  throw py::value_error(std::string(what) + ": expected shape (6,) or (n, 6), km and km/s");
}

State Row(const Array& a, std::size_t i) {
  State x;
  const double* p = a.data() + (a.ndim() == 1 ? 0 : i * 6);
  for (int k = 0; k < 6; ++k) x[k] = p[k];
  return x;
}

// Applies f(chief_i, x_i) row by row, with the shape of the larger argument.
template <typename F>
py::array_t<double> Map(const Array& chief, const Array& x, F f) {
  const std::size_t nc = StateRows(chief, "chief");
  const std::size_t nx = StateRows(x, "state");
  if (nc != nx && nc != 1 && nx != 1)
    throw py::value_error("chief and state have " + std::to_string(nc) + " and " +
                          std::to_string(nx) + " rows");
  const std::size_t n = std::max(nc, nx);
  const bool one = chief.ndim() == 1 && x.ndim() == 1;
  py::array_t<double> out(one ? std::vector<py::ssize_t>{6}
                              : std::vector<py::ssize_t>{static_cast<py::ssize_t>(n), 6});
  double* o = out.mutable_data();
  {
    py::gil_scoped_release release;
    for (std::size_t i = 0; i < n; ++i) {
      const State r = f(Row(chief, nc == 1 ? 0 : i), Row(x, nx == 1 ? 0 : i));
      for (int k = 0; k < 6; ++k) o[i * 6 + k] = r[k];
    }
  }
  return out;
}

}  // namespace

void BindFrames(py::module_& m) {
  m.def(
      "to_vnb",
      [](const Array& chief, const Array& x, double mu) {
        return Map(chief, x,
                   [mu](const State& c, const State& s) { return astro::ToRotatingVnb(c, s, mu); });
      },
      py::arg("chief"), py::arg("x"), py::arg("mu_km3_s2"));
  m.def(
      "from_vnb",
      [](const Array& chief, const Array& rel, double mu) {
        return Map(chief, rel, [mu](const State& c, const State& r) {
          return astro::FromRotatingVnb(c, r, mu);
        });
      },
      py::arg("chief"), py::arg("rel"), py::arg("mu_km3_s2"));
  m.def(
      "to_lvlh",
      [](const Array& chief, const Array& x) { return Map(chief, x, astro::ToRotatingLvlh); },
      py::arg("chief"), py::arg("x"));
  m.def(
      "from_lvlh",
      [](const Array& chief, const Array& rel) { return Map(chief, rel, astro::FromRotatingLvlh); },
      py::arg("chief"), py::arg("rel"));
  m.def(
      "elements_to_state",
      [](double a_km, double e, double i_rad, double raan_rad, double argp_rad, double nu_rad,
         double mu) {
        if (!(a_km > 0.0) || !(e >= 0.0 && e < 1.0))
          throw py::value_error("elements: need a_km > 0 and 0 <= e < 1 (an ellipse)");
        return StateArray(astro::ElementsToState({a_km, e, i_rad, raan_rad, argp_rad, nu_rad}, mu));
      },
      py::arg("a_km"), py::arg("e"), py::arg("i_rad"), py::arg("raan_rad"), py::arg("argp_rad"),
      py::arg("nu_rad"), py::arg("mu_km3_s2"));
  m.def(
      "state_to_elements",
      [](const Array& x, double mu) {
        if (StateRows(x, "x") != 1 || x.ndim() != 1)
          throw py::value_error("x: expected one state, shape (6,)");
        const astro::OrbitalElements el = astro::StateToElements(Row(x, 0), mu);
        py::dict d;
        d["a_km"] = el.a_km;
        d["e"] = el.e;
        d["i_rad"] = el.i_rad;
        d["raan_rad"] = el.raan_rad;
        d["argp_rad"] = el.argp_rad;
        d["nu_rad"] = el.nu_rad;
        return d;
      },
      py::arg("x"), py::arg("mu_km3_s2"));
  m.def(
      "calendar_after",
      [](const std::string& epoch, double elapsed_s, int decimals) {
        try {
          return astro::CalendarAfter(astro::ParseEpoch(epoch), elapsed_s, decimals);
        } catch (const std::invalid_argument& e) {
          throw py::value_error(e.what());
        }
      },
      py::arg("epoch"), py::arg("elapsed_s"), py::arg("decimals") = 6);
}

}  // namespace ltsg::python

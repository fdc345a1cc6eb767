// SPDX-License-Identifier: MIT
// The Deputy's start in the form the file gives it (README "The Deputy's start"): ECI, the
// Chief's rotating VNB or LVLH frame, or the Deputy's own elements, made ECI once so that every
// later step, the resolved scenario and its hash see one form.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>

#include "config/scenario_internal.hpp"
#include "ltsg/astro/frames.hpp"

namespace ltsg::config::internal {
namespace {

struct StartForm {
  const char* name;
  const char* label;
  std::vector<const char*> keys;
};

const std::array<StartForm, 4>& Forms() {
  static const std::array<StartForm, 4> forms = {{
      {"eci", "ECI", {"deputy.dr_eci_km", "deputy.dv_eci_km_s"}},
      {"vnb", "VNB", {"deputy.dr_vnb_km", "deputy.dv_vnb_km_s"}},
      {"lvlh", "LVLH", {"deputy.dr_lvlh_km", "deputy.dv_lvlh_km_s"}},
      {"elements",
       "elements",
       {"deputy.elements.a_km", "deputy.elements.e", "deputy.elements.i_rad",
        "deputy.elements.raan_rad", "deputy.elements.argp_rad", "deputy.elements.nu0_rad"}},
  }};
  return forms;
}

double Number(const std::map<std::string, Value>& v, const char* key) {
  return std::get<double>(v.at(key));
}
Vector3 Vec3(const std::map<std::string, Value>& v, const char* key) {
  const auto& a = std::get<std::vector<double>>(v.at(key));
  return {a[0], a[1], a[2]};
}
std::vector<double> AsVector(const Vector3& x) { return {x[0], x[1], x[2]}; }

}  // namespace

void Loader::LetOverriddenStartWin(toml::table& root, const std::set<std::string>& overridden) {
  for (const StartForm& form : Forms()) {
    const bool set = std::any_of(form.keys.begin(), form.keys.end(),
                                 [&](const char* k) { return overridden.count(k) > 0; });
    if (!set) continue;
    for (const StartForm& other : Forms()) {
      if (&other == &form) continue;
      for (const char* key : other.keys) {
        if (overridden.count(key) > 0) continue;  // both set: ResolveStart names the conflict
        const std::string_view k(key);
        const std::size_t dot = k.rfind('.');
        if (toml::table* t = root.at_path(k.substr(0, dot)).as_table()) t->erase(k.substr(dot + 1));
      }
    }
    if (toml::table* d = root.at_path("deputy.elements").as_table(); d != nullptr && d->empty())
      root.at_path("deputy").as_table()->erase("elements");
  }
}

std::string Loader::ResolveStart(std::map<std::string, Value>& values) const {
  const StartForm* given = nullptr;
  for (const StartForm& form : Forms()) {
    const auto key = std::find_if(form.keys.begin(), form.keys.end(),
                                  [&](const char* k) { return values.count(k) > 0; });
    if (key == form.keys.end()) continue;
    if (given != nullptr)
      Fail(*key, fmt::format("the Deputy's start is given twice, in {} and in {}: keep one form",
                             given->label, form.label));
    given = &form;
  }
  if (given == nullptr)
    Fail("deputy.dr_eci_km",
         "missing required key: the Deputy's start, as deputy.dr_eci_km + dv_eci_km_s (ECI), "
         "deputy.dr_vnb_km + dv_vnb_km_s (VNB), deputy.dr_lvlh_km + dv_lvlh_km_s (LVLH) or "
         "[deputy.elements]");
  for (const char* key : given->keys)
    if (values.count(key) == 0)
      Fail(key, fmt::format("missing: a start in {} needs {}", given->label,
                            fmt::join(given->keys, ", ")));
  if (std::string_view(given->name) == "eci") return given->name;

  const double mu = Number(values, "chief.mu_km3_s2");
  const astro::OrbitalElements chief_elements{
      Number(values, "chief.a_km"),     Number(values, "chief.e"),
      Number(values, "chief.i_rad"),    Number(values, "chief.raan_rad"),
      Number(values, "chief.argp_rad"), Number(values, "chief.nu0_rad")};
  const State chief = astro::ElementsToState(chief_elements, mu);
  State deputy;
  const std::string_view name = given->name;
  if (name == "vnb" || name == "lvlh") {
    State rel;
    rel << Vec3(values, given->keys[0]), Vec3(values, given->keys[1]);
    deputy = name == "vnb" ? astro::FromRotatingVnb(chief, rel, mu)
                           : astro::FromRotatingLvlh(chief, rel);
  } else {
    const astro::OrbitalElements e{
        Number(values, "deputy.elements.a_km"),     Number(values, "deputy.elements.e"),
        Number(values, "deputy.elements.i_rad"),    Number(values, "deputy.elements.raan_rad"),
        Number(values, "deputy.elements.argp_rad"), Number(values, "deputy.elements.nu0_rad")};
    deputy = astro::ElementsToState(e, mu);
  }
  values["deputy.dr_eci_km"] = AsVector(deputy.head<3>() - chief.head<3>());
  values["deputy.dv_eci_km_s"] = AsVector(deputy.tail<3>() - chief.tail<3>());
  return given->name;
}

}  // namespace ltsg::config::internal

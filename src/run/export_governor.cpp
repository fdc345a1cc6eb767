// SPDX-License-Identifier: MIT
#include "ltsg/run/export_governor.hpp"

#include <chrono>
#include <cmath>
#include <memory>
#include <optional>

#include "ltsg/common/errors.hpp"
#include "ltsg/governor/certificate.hpp"
#include "ltsg/run/governor_factory.hpp"
#include "ltsg/run/scenario_options.hpp"
#include "ltsg/sim/dispersion.hpp"

namespace ltsg::run {

governor::ClosedLoopModel ExportedModelOf(const config::Scenario& sc,
                                          const ExportGovernorOptions& o) {
  governor::ClosedLoopOptions loop = sc.closed_loop;
  if (o.table_step_s != 0.0) {
    if (!(o.table_step_s > 0.0 && std::isfinite(o.table_step_s)))
      throw InputError("--table-step", "", "must be a node spacing > 0 s");
    loop.table_step_s = o.table_step_s;
  }
  governor::ClosedLoopModel model = GovernorModelOf(sc, governor::ClosedLoopModel(sc.chief, loop));
  if (o.ephemeris_precision == astro::TablePrecision::kDouble &&
      o.gains_precision == astro::TablePrecision::kDouble)
    return model;
  const astro::ChiefEphemeris& e = model.ephemeris();
  const control::GainSchedule& g = model.gains();
  auto eph = std::make_shared<const astro::ChiefEphemeris>(e.orbit(), e.size(), e.NodeValues(),
                                                           o.ephemeris_precision);
  auto gains = std::make_shared<const control::GainSchedule>(
      model.options().gains, g.size(), g.node_step_s(), g.NodeValues(), o.gains_precision);
  return governor::ClosedLoopModel(model.options(), eph, gains);
}

ExportedGovernor ExportGovernor(const config::Scenario& sc, const ExportGovernorOptions& o) {
  if (o.governor != "tsg" && o.governor != "ltsg")
    throw InputError("--governor", o.governor,
                     "a governor file holds a shift governor: tsg or ltsg");
  const auto start = std::chrono::steady_clock::now();
  const governor::ClosedLoopModel model = ExportedModelOf(sc, o);
  std::unique_ptr<governor::TerminalCertificate> certificate;
  if (sc.tsg.verification == governor::Verification::kCertified)
    certificate = std::make_unique<governor::TerminalCertificate>(model, sc.certificate);

  flight::GovernorFileSettings s;
  s.scenario_name = sc.name;
  s.scenario_hash = sc.hash;
  s.options = HybridOptionsOf(sc);
  s.inference_precision = sc.inference.precision;
  s.portable_inference = o.portable_inference;
  std::optional<learn::PredictorModel> predictor;
  if (o.governor == "ltsg") {
    predictor = PredictorModelFor({"ltsg"}, sc, o.models_dir);
    if (predictor->features == learn::FeatureSet::kOrbit)
      throw InputError(o.models_dir.empty() ? "--models" : o.models_dir, "features",
                       "a family model (orbit features) is not in governor files v1 "
                       "(docs/flight.md): export a model trained for this orbit (ltsg learn)");
    s.kind = flight::GovernorKind::kLtsg;
    s.predictor = &*predictor;
    s.model_name = predictor->name;
  }
  const sim::MissionOptions mission = MissionOptionsOf(sc, 1, 0);
  s.mission.deputy0 = sim::NominalStart(model, 0, sc.deputy_mean);
  s.mission.update_every_steps = mission.update_every_steps;
  s.mission.total_steps =
      static_cast<long>(std::ceil(mission.duration_periods * model.period_s() / model.dt_s()));

  ExportedGovernor out;
  out.bytes = flight::EncodeGovernorFile(model, certificate.get(), s);
  out.build_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::string why;
  const auto loaded = flight::FlightGovernor::Load(out.bytes.data(), out.bytes.size(), &why);
  if (!loaded) throw std::runtime_error("export-governor: the file written does not load: " + why);
  out.footprint = loaded->footprint();
  return out;
}

}  // namespace ltsg::run

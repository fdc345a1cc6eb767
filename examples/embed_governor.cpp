// SPDX-License-Identifier: MIT
// Embedding the Time Shift Governor in your own control loop (read this first).
// Build against the installed package: find_package(ltsg) and link ltsg::ltsg.
#include <cstdio>

#include "ltsg/governor/shift_governor.hpp"
#include "ltsg/io/config_files.hpp"
#include "ltsg/sim/dispersion.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SCENARIO.toml\n", argv[0]);
    return 2;
  }
  // 1. A validated scenario: Chief orbit, controller, constraints, governor options.
  const ltsg::config::Scenario sc = ltsg::io::LoadScenario(argv[1]);
  // 2. The immutable model: Chief ephemeris and DTLQ gain table (share it between threads).
  const ltsg::governor::ClosedLoopModel model(sc.chief, sc.closed_loop);
  // 3. The terminal certificate lets accepted shifts verify early (same verdicts as a full
  //    one-orbit simulation); then your governor instance, which holds t_back (one per vehicle).
  const ltsg::governor::TerminalCertificate certificate(model, sc.certificate);
  ltsg::governor::TsgGovernor governor(model, sc.tsg, &certificate);

  ltsg::State deputy = ltsg::sim::NominalStart(model, 0, sc.deputy_mean);  // your navigation
  if (!governor.Initialize(0, deputy).feasible) return 1;
  const long steps = static_cast<long>(model.period_s() / model.dt_s());  // fly one period
  for (long k = 0; k < steps; ++k) {
    // 4. Every P_TSG, the governor updates t_back from the current Deputy state.
    if (k > 0 && k % sc.mission.update_every_steps == 0 && !governor.finished()) {
      const ltsg::governor::UpdateSummary u = governor.Update(k, deputy);
      if (k % 500 == 0)
        std::printf("t = %5ld s  t_back = %9.5f s  (%d predictions)\n", k, u.t_back_s,
                    u.predictions);
    }
    // 5. Your controller tracks the virtual target X_c(t + t_back); here, the library's DTLQ.
    const ltsg::Vector3 u_km_s2 = model.Control(k, deputy, governor.t_back_s());
    deputy = model.Propagate(deputy, u_km_s2);  // your plant (here: the same two-body model)
  }
  const double d_km = (ltsg::Position(deputy) - ltsg::Position(model.ChiefAt(steps))).norm();
  std::printf("after one period: t_back = %.5f s, distance to the Chief %.3e km\n",
              governor.t_back_s(), d_km);
  return governor.finished() ? 0 : 1;
}

// SPDX-License-Identifier: MIT
#include "ltsg/sim/dispersion.hpp"

#include "ltsg/astro/frames.hpp"
#include "ltsg/common/check.hpp"
#include "ltsg/common/random.hpp"

namespace ltsg::sim {

void DispersionOptions::Validate() const {
  LTSG_CHECK_ARG(position_sigma_frac >= 0.0 && std::isfinite(position_sigma_frac),
                 "dispersion.position_sigma_frac must be >= 0");
  LTSG_CHECK_ARG(velocity_sigma_frac >= 0.0 && std::isfinite(velocity_sigma_frac),
                 "dispersion.velocity_sigma_frac must be >= 0");
  LTSG_CHECK_ARG(max_draws >= 1, "dispersion.max_draws must be >= 1");
  LTSG_CHECK_ARG(position_sigma_vnb_km.allFinite() && (position_sigma_vnb_km.array() >= 0).all() &&
                     velocity_sigma_vnb_km_s.allFinite() &&
                     (velocity_sigma_vnb_km_s.array() >= 0).all(),
                 "dispersion VNB sigmas must be finite and >= 0");
}

State DrawRelativeStart(const governor::ClosedLoopModel& model,
                        long k0,
                        const RelativeStart& mean,
                        const DispersionOptions& options,
                        Random& rng) {
  const State chief = model.ChiefAt(k0);
  State z;
  for (int i = 0; i < 6; ++i) z[i] = rng.Normal();
  if (options.in_vnb) {
    const double mu = model.options().mu_km3_s2;
    State rel = astro::ToRotatingVnb(chief, NominalStart(model, k0, mean), mu);
    rel.head<3>() += options.position_sigma_vnb_km.cwiseProduct(z.head<3>());
    rel.tail<3>() += options.velocity_sigma_vnb_km_s.cwiseProduct(z.tail<3>());
    return astro::FromRotatingVnb(chief, rel, mu) - chief;
  }
  // The SPEC's draw, as every campaign so far drew it (same operations, same bits).
  const double s_p = options.position_sigma_frac * mean.dr_eci_km.norm();
  const double s_v = options.velocity_sigma_frac * mean.dv_eci_km_s.norm();
  State rel;
  rel << mean.dr_eci_km, mean.dv_eci_km_s;
  for (int i = 0; i < 3; ++i) rel[i] += s_p * z[i];
  for (int i = 3; i < 6; ++i) rel[i] += s_v * z[i];
  return rel;
}

State NominalStart(const governor::ClosedLoopModel& model, long k0, const RelativeStart& mean) {
  State rel;
  rel << mean.dr_eci_km, mean.dv_eci_km_s;
  return model.ChiefAt(k0) + rel;
}

bool SatisfiesConstraints(const governor::ClosedLoopModel& model, long k0, const State& deputy) {
  return model.constraints().CheckState(model.ChiefAt(k0), deputy) == constraints::Violation::kNone;
}

DispersedStart DrawFeasibleStart(const governor::ClosedLoopModel& model,
                                 long k0,
                                 const RelativeStart& mean,
                                 const DispersionOptions& options,
                                 const governor::TsgOptions& tsg,
                                 std::uint64_t master_seed,
                                 std::uint64_t run_index,
                                 const std::atomic<bool>* cancel) {
  options.Validate();
  Random rng(master_seed, run_index);
  const State chief = model.ChiefAt(k0);
  DispersedStart out;
  while (out.draws < options.max_draws) {
    if (cancel != nullptr && cancel->load()) {
      out.interrupted = true;
      break;
    }
    ++out.draws;
    const State rel = DrawRelativeStart(model, k0, mean, options, rng);
    const State deputy = chief + rel;
    if (!SatisfiesConstraints(model, k0, deputy)) continue;
    governor::InitialShiftSummary init = governor::FindInitialShift(model, k0, deputy, tsg);
    if (!init.feasible) continue;
    out.accepted = true;
    out.deputy_eci = deputy;
    out.relative_eci = rel;
    out.initial_shift = init;
    break;
  }
  out.rejected = out.accepted ? out.draws - 1 : out.draws;
  return out;
}

}  // namespace ltsg::sim

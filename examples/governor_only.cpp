// SPDX-License-Identifier: MIT
// The governor alone, as flight code embeds it: options built in C++ (no scenario file), the
// bisection TSG with its terminal certificate, and a plant loop of your own. Links
// ltsg::governor only: Eigen, no file-format library (docs/architecture.md).
#include <cmath>
#include <cstdio>
#include <numbers>

#include "ltsg/astro/orbital_elements.hpp"
#include "ltsg/governor/certificate.hpp"
#include "ltsg/governor/closed_loop_model.hpp"
#include "ltsg/governor/shift_governor.hpp"

namespace {

// Your plant: two-body gravity plus the commanded acceleration held over dt (km, km/s, km/s^2),
// integrated with 10 RK4 substeps where the governor's model takes one.
ltsg::State PlantStep(const ltsg::State& x, const ltsg::Vector3& u, double mu, double dt) {
  auto f = [&](const ltsg::State& s) {
    const ltsg::Vector3 r = s.head<3>();
    ltsg::State d;
    d.head<3>() = s.tail<3>();
    d.tail<3>() = -mu * r / std::pow(r.norm(), 3) + u;
    return d;
  };
  ltsg::State s = x;
  const double h = dt / 10.0;
  for (int i = 0; i < 10; ++i) {
    const ltsg::State k1 = f(s), k2 = f(s + 0.5 * h * k1), k3 = f(s + 0.5 * h * k2),
                      k4 = f(s + h * k3);
    s += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return s;
}

}  // namespace

int main() {
  using namespace ltsg;
  constexpr double kDeg = std::numbers::pi / 180.0;
  // The Chief: the ISS-like orbit of scenarios/leo.toml, elements at t = 0.
  const astro::OrbitalElements chief{6798.281637, 0.000551, 0.900516, 5.909781, 1.872335, 2.1555};
  governor::ClosedLoopOptions loop;  // dt = 1 s, Q = diag(10,10,10,1,1,1), R = I
  loop.constraints.approach = constraints::ApproachSide::kMinusVbar;
  loop.constraints.cone_half_angle_rad = 20.0 * kDeg;
  loop.constraints.u_max_km_s2 = 5e-4;
  loop.constraints.g1_km = 5.0;
  loop.constraints.g2_1_s = 20.0;
  loop.constraints.g3_km_s = 1e-3;
  const governor::ClosedLoopModel model(chief, loop);  // build once, share between threads

  governor::TsgOptions tsg;
  tsg.verification = governor::Verification::kCertified;
  const governor::TerminalCertificate certificate(model, governor::CertificateOptions{});
  governor::TsgGovernor gov(model, tsg, &certificate);  // one per vehicle
  const long update_every = 10;                         // P_TSG = 10 s

  // Your navigation: the Deputy 25 to 28 km off the Chief per axis (ECI, km and km/s).
  State deputy = model.ChiefAt(0);
  deputy.head<3>() += Vector3(-25.9809, 27.8498, 22.7715);
  deputy.tail<3>() += Vector3(-0.0350, -0.0066, -0.0234);
  if (!gov.Initialize(0, deputy).feasible) {
    std::fprintf(stderr, "no feasible initial shift from this start\n");
    return 1;
  }
  std::printf("initial shift %.3f s\n", gov.t_back_s());
  const long steps = static_cast<long>(2.0 * model.period_s() / model.dt_s());
  long violations = 0, k = 0;
  double distance_km = 0.0;
  for (; k < steps; ++k) {
    const State chief_k = model.ChiefAt(k);
    distance_km = (Position(deputy) - Position(chief_k)).norm();
    if (distance_km < loop.constraints.r_contact_km) break;  // docked
    // Your plant differs from the model (10 substeps): keep updating until capture.
    if (k > 0 && k % update_every == 0) {
      const governor::UpdateSummary u = gov.Update(k, deputy);
      if (u.unverified) std::printf("t = %ld s: no verified shift (SPEC 5)\n", k);
    }
    const Vector3 u_km_s2 = model.Control(k, deputy, gov.t_back_s());
    if (model.constraints().CheckState(chief_k, deputy) != constraints::Violation::kNone)
      ++violations;
    deputy = PlantStep(deputy, u_km_s2, loop.mu_km3_s2, model.dt_s());
    if (k % 1000 == 0)
      std::printf("t = %5ld s  t_back = %9.4f s  distance %8.3f km\n", k, gov.t_back_s(),
                  distance_km);
  }
  std::printf("%s at t = %ld s, %.4f km from the Chief, %ld violating steps\n",
              k < steps ? "docked" : "not docked", k, distance_km, violations);
  return k < steps && violations == 0 ? 0 : 1;
}

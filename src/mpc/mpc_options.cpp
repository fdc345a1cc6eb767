// SPDX-License-Identifier: MIT
#include "ltsg/mpc/mpc_options.hpp"

#include <cmath>

#include "ltsg/common/check.hpp"

namespace ltsg::mpc {

void MpcOptions::Validate() const {
  LTSG_CHECK_ARG(sample_s > 0.0 && std::isfinite(sample_s), "mpc.sample_s must be > 0");
  LTSG_CHECK_ARG(horizon >= 2 && horizon <= 10000, "mpc.horizon must be in [2, 10000]");
  LTSG_CHECK_ARG(cone_faces >= 3 && cone_faces <= 64, "mpc.cone_faces must be in [3, 64]");
  LTSG_CHECK_ARG(cone_margin_deg >= 0.0 && cone_margin_deg < 90.0,
                 "mpc.cone_margin_deg must be in [0, 90)");
  LTSG_CHECK_ARG(tracking_m_s_per_km >= 0.0 && std::isfinite(tracking_m_s_per_km),
                 "mpc.tracking_m_s_per_km must be >= 0");
  LTSG_CHECK_ARG(terminal_factor >= 1.0 && std::isfinite(terminal_factor),
                 "mpc.terminal_factor must be >= 1");
  LTSG_CHECK_ARG(contact_speed_km_s > 0.0 && std::isfinite(contact_speed_km_s),
                 "mpc.contact_speed_km_s must be > 0");
  LTSG_CHECK_ARG(speed_gain_1_s >= 0.0 && std::isfinite(speed_gain_1_s),
                 "mpc.speed_gain_1_s must be >= 0");
  LTSG_CHECK_ARG(relax_m_s_per_km >= 0.0 && std::isfinite(relax_m_s_per_km),
                 "mpc.relax_m_s_per_km must be >= 0");
  LTSG_CHECK_ARG(max_iterations >= 1, "mpc.max_iterations must be >= 1");
  LTSG_CHECK_ARG(max_range_km > 0.0, "mpc.max_range_km must be > 0");
}

}  // namespace ltsg::mpc

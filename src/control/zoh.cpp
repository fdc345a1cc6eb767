// SPDX-License-Identifier: MIT
#include "ltsg/control/zoh.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include "ltsg/common/check.hpp"

namespace ltsg::control {

DiscreteSystem DiscretizeZoh(const ContinuousSystem& sys, double dt_s) {
  LTSG_CHECK_ARG(dt_s > 0.0 && std::isfinite(dt_s), "dt_s must be > 0");
  Eigen::Matrix<double, 9, 9> m = Eigen::Matrix<double, 9, 9>::Zero();
  m.topLeftCorner<6, 6>() = sys.A * dt_s;
  m.topRightCorner<6, 3>() = sys.B * dt_s;
  const Eigen::Matrix<double, 9, 9> e = m.exp();  // Pade with scaling and squaring
  DiscreteSystem d;
  d.A_d = e.topLeftCorner<6, 6>();
  d.B_d = e.topRightCorner<6, 3>();
  return d;
}

}  // namespace ltsg::control

// SPDX-License-Identifier: MIT
// The MPC's LP against an independent solver: scipy's linprog (HiGHS) solved the LP of a short
// LEO plan offline (scripts/mpc_lp_oracle.py); its LP and optimum are the fixture. The LP built
// today must equal the fixture's, and CLP must reach scipy's optimum.
#include "ltsg/mpc/linear_program.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "ltsg/constraints/constraint_set.hpp"
#include "ltsg/mpc/mpc_guidance.hpp"
#include "testing/fixtures.hpp"

namespace ltsg::mpc {
namespace {

using nlohmann::json;
const char* kFixture = "tests/mpc/fixtures/plan_lp_leo_n4.json";

// The fixture's plan: the LEO nominal start, 4 plan steps.
LinearProgram FixturePlan() {
  MpcOptions o = testing::ShippedScenario("leo").mpc;
  o.horizon = 4;
  const MpcGuidance g(testing::ShippedModel("leo"), o);
  return BuildPlanLp(g.ProblemAt(0, testing::NominalDeputy("leo")));
}

json Bounds(const std::vector<double>& v) {
  json a = json::array();
  for (const double x : v) a.push_back(std::isinf(x) ? json(nullptr) : json(x));
  return a;
}
std::vector<double> Bounds(const json& a, double missing) {
  std::vector<double> v;
  for (const auto& x : a) v.push_back(x.is_null() ? missing : x.get<double>());
  return v;
}

json ToJson(const LinearProgram& lp) {
  return {{"cols", lp.cols},
          {"rows", lp.rows},
          {"start", lp.start},
          {"index", lp.index},
          {"value", lp.value},
          {"obj", lp.obj},
          {"col_lb", Bounds(lp.col_lb)},
          {"col_ub", Bounds(lp.col_ub)},
          {"row_lb", Bounds(lp.row_lb)},
          {"row_ub", Bounds(lp.row_ub)}};
}

LinearProgram FromJson(const json& j) {
  LinearProgram lp;
  const double inf = LinearProgram::kInf;
  lp.cols = j.at("cols").get<int>();
  lp.rows = j.at("rows").get<int>();
  lp.start = j.at("start").get<std::vector<int>>();
  lp.index = j.at("index").get<std::vector<int>>();
  lp.value = j.at("value").get<std::vector<double>>();
  lp.obj = j.at("obj").get<std::vector<double>>();
  lp.col_lb = Bounds(j.at("col_lb"), -inf);
  lp.col_ub = Bounds(j.at("col_ub"), inf);
  lp.row_lb = Bounds(j.at("row_lb"), -inf);
  lp.row_ub = Bounds(j.at("row_ub"), inf);
  return lp;
}

void ExpectNear(const std::vector<double>& a, const std::vector<double>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (std::isinf(a[k]) || std::isinf(b[k])) {
      ASSERT_EQ(a[k], b[k]) << what << "[" << k << "]";
    } else {
      ASSERT_NEAR(a[k], b[k], 1e-9 * std::max(1.0, std::abs(b[k]))) << what << "[" << k << "]";
    }
  }
}

json ReadFixture() {
  std::ifstream in(testing::SourcePath(kFixture));
  if (!in) throw std::runtime_error(std::string("missing fixture ") + kFixture);
  return json::parse(in);
}

// LTSG_WRITE_MPC_LP=FILE writes the plan's LP for scripts/mpc_lp_oracle.py to solve.
TEST(PlanLp, MatchesTheFixtureSolvedByScipy) {
  const LinearProgram built = FixturePlan();
  if (const char* out = std::getenv("LTSG_WRITE_MPC_LP")) std::ofstream(out) << ToJson(built);
  const json f = ReadFixture();
  const LinearProgram lp = FromJson(f.at("lp"));
  ASSERT_EQ(built.cols, lp.cols);
  ASSERT_EQ(built.rows, lp.rows);
  ASSERT_EQ(built.start, lp.start) << "the formulation changed: rerun scripts/mpc_lp_oracle.py";
  ASSERT_EQ(built.index, lp.index);
  ExpectNear(built.value, lp.value, "value");
  ExpectNear(built.obj, lp.obj, "obj");
  ExpectNear(built.col_lb, lp.col_lb, "col_lb");
  ExpectNear(built.col_ub, lp.col_ub, "col_ub");
  ExpectNear(built.row_lb, lp.row_lb, "row_lb");
  ExpectNear(built.row_ub, lp.row_ub, "row_ub");

  LpSolver solver(10000);
  const LpResult r = solver.Solve(lp, false);
  ASSERT_EQ(r.status, LpResult::Status::kOptimal);
  const double scipy = f.at("objective").get<double>();
  EXPECT_NEAR(r.objective, scipy, 1e-7 * std::abs(scipy));
  // The same first input (the LP's optimum is unique here: scipy and CLP agree to 1e-9 of u_max).
  const std::vector<double> xs = f.at("x").get<std::vector<double>>();
  const double u_max = testing::ShippedScenario("leo").closed_loop.constraints.u_max_km_s2;
  EXPECT_LT((FirstInput(r.x, u_max) - FirstInput(xs, u_max)).norm(), 1e-6 * u_max);
  // CLP's solution is feasible in the LP (to its tolerance, in the LP's scaled units).
  std::vector<double> ax(static_cast<std::size_t>(lp.rows), 0.0);
  for (int c = 0; c < lp.cols; ++c)
    for (int e = lp.start[static_cast<std::size_t>(c)];
         e < lp.start[static_cast<std::size_t>(c) + 1]; ++e)
      ax[static_cast<std::size_t>(lp.index[static_cast<std::size_t>(e)])] +=
          lp.value[static_cast<std::size_t>(e)] * r.x[static_cast<std::size_t>(c)];
  for (int i = 0; i < lp.rows; ++i) {
    const auto I = static_cast<std::size_t>(i);
    EXPECT_GE(ax[I], lp.row_lb[I] - 1e-6) << "row " << i;
    EXPECT_LE(ax[I], lp.row_ub[I] + 1e-6) << "row " << i;
  }
}

TEST(PlanLp, WarmStartReachesTheSameOptimumInFewerIterations) {
  const auto& sc = testing::ShippedScenario("leo");
  const auto& model = testing::ShippedModel("leo");
  const MpcGuidance g(model, sc.mpc);
  const State x0 = testing::NominalDeputy("leo");
  const PlanProblem p0 = g.ProblemAt(0, x0);
  LpSolver warm(20000);
  ASSERT_EQ(warm.Solve(BuildPlanLp(p0), false).status, LpResult::Status::kOptimal);
  // The next plan, 30 s later, from the state the first plan predicted.
  const long next = std::lround(sc.mpc.sample_s / model.dt_s());
  const Vector3 u = FirstInput(warm.Solve(BuildPlanLp(p0), false).x, 5e-4);
  State x = x0;
  for (long k = 0; k < next; ++k) x = model.Propagate(x, u);
  const LinearProgram lp1 = BuildPlanLp(g.ProblemAt(next, x));
  const int rows = RowsPerStep(sc.mpc.cone_faces);
  const LpResult w = warm.Solve(lp1, true, kColsPerStep, rows);
  LpSolver cold(20000);
  const LpResult c = cold.Solve(lp1, false);
  ASSERT_EQ(w.status, LpResult::Status::kOptimal);
  ASSERT_EQ(c.status, LpResult::Status::kOptimal);
  EXPECT_NEAR(w.objective, c.objective, 1e-7 * std::abs(c.objective));
  EXPECT_LT(w.iterations, c.iterations);
}

TEST(PlanLp, SpeedRowsAreInsideTheSoftDockingBound) {
  // Any (p, v) meeting the pyramid and the speed rows meets h3 <= 0 and the approach bound.
  const auto& sc = testing::ShippedScenario("leo");
  const auto& c = sc.closed_loop.constraints;
  const MpcGuidance g(testing::ShippedModel("leo"), sc.mpc);
  const PlanProblem p = g.ProblemAt(0, testing::NominalDeputy("leo"));
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const Vector3& d = p.axis.front();
  int tried = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vector3 pos = (d + 0.3 * Vector3(n01(rng), n01(rng), n01(rng))) * 6.0 * u01(rng);
    bool in = true;
    for (const Vector3& nf : p.faces.front()) in = in && nf.dot(pos) >= 0.0;
    if (!in) continue;
    const double limit = std::min(c.g3_km_s + c.g2_1_s * d.dot(pos),
                                  p.contact_speed_km_s + p.speed_gain_1_s * d.dot(pos)) /
                         std::sqrt(3.0);
    const Vector3 v = limit * Vector3(2 * u01(rng) - 1, 2 * u01(rng) - 1, 2 * u01(rng) - 1);
    ++tried;
    EXPECT_LE(constraints::SoftDockingValue(pos, v, c.g2_1_s, c.g3_km_s), 0.0);
    EXPECT_LE(v.norm(), p.contact_speed_km_s + p.speed_gain_1_s * pos.norm());
  }
  EXPECT_GT(tried, 1000);
}

}  // namespace
}  // namespace ltsg::mpc

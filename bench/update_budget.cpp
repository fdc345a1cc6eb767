// SPDX-License-Identifier: MIT
// The update budget (governor.max_prediction_steps, SPEC §5): worst-case and p99 work of one
// update, in control steps (machine-independent) and seconds, on both orbits for the TSG and the
// L-TSG, without a budget and with budgets of 1, 2 and 4 horizons, and what each budget costs in
// docking time and delta-V. Flies `--runs` dispersed runs of seed `--seed` per case on `--jobs`
// threads (every figure but the seconds is identical for any thread count).
//
//   ltsg_update_budget [--runs 100] [--seed 1] [--jobs 2] [--out bench/results/budget.json]
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "ltsg/governor/hybrid_governor.hpp"
#include "ltsg/governor/shift_governor.hpp"
#include "ltsg/io/config_files.hpp"
#include "ltsg/io/model_file.hpp"
#include "ltsg/run/governor_factory.hpp"
#include "ltsg/run/scenario_options.hpp"
#include "ltsg/sim/dispersion.hpp"
#include "ltsg/sim/mission.hpp"

namespace {

using namespace ltsg;

struct Run {
  bool success = false;
  long violations = 0;
  bool flagged = false;
  long budget_limited = 0;
  std::optional<double> dock_time_s;
  double delta_v_km_s = 0.0;
  std::vector<long> steps;     // per active update: prediction + extension steps
  std::vector<double> time_s;  // per active update
};

Run Fly(const config::Scenario& sc,
        const governor::ClosedLoopModel& model,
        const governor::TerminalCertificate& cert,
        const learn::PredictorModel* pm,
        std::uint64_t seed,
        std::uint64_t index) {
  const sim::DispersedStart d =
      sim::DrawFeasibleStart(model, 0, sc.deputy_mean, sc.dispersion, sc.tsg, seed, index);
  if (!d.accepted) throw std::runtime_error(fmt::format("run {}: no feasible start", index));
  const run::GovernorInstance gov =
      run::MakeGovernor(pm != nullptr ? "ltsg" : "tsg", sc, model, &cert, pm);
  sim::MissionOptions mo = run::MissionOptionsOf(sc, seed, index);
  mo.record_trajectory = false;
  const sim::MissionResult m = gov.Fly(model, d.deputy_eci, mo);
  Run r;
  r.success = m.success;
  r.violations = m.violations;
  r.flagged = m.flagged();
  r.budget_limited = m.budget_limited_updates;
  r.dock_time_s = m.dock_time_s;
  r.delta_v_km_s = m.delta_v_km_s;
  for (const auto& u : m.updates) {
    r.steps.push_back(u.steps + u.extension_steps);
    r.time_s.push_back(u.time_s);
  }
  return r;
}

template <typename T>
T Quantile(std::vector<T> v, double q) {
  if (v.empty()) return T{};
  std::sort(v.begin(), v.end());
  const std::size_t i =
      std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())));
  return v[i];
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 100, jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::uint64_t seed = 1;
  std::string out = "bench/results/update_budget.json";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--runs")
      runs = std::atoi(argv[i + 1]);
    else if (flag == "--seed")
      seed = std::strtoull(argv[i + 1], nullptr, 10);
    else if (flag == "--jobs")
      jobs = std::atoi(argv[i + 1]);
    else if (flag == "--out")
      out = argv[i + 1];
    else {
      fmt::print(stderr, "unknown flag {}\n", flag);
      return 2;
    }
  }
  if (runs < 1 || jobs < 1) {
    fmt::print(stderr, "--runs and --jobs must be >= 1\n");
    return 2;
  }
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  fmt::print(
      "| orbit | governor | budget (horizons) | success | violations | flagged runs | "
      "budget-limited updates | update steps p99 / max | update ms p99 / max | dock time "
      "mean (s) | delta-V mean (km/s) |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const char* name : {"leo", "molniya"}) {
    const config::Scenario base =
        io::LoadScenario(std::string(LTSG_SOURCE_DIR) + "/scenarios/" + name + ".toml");
    const governor::ClosedLoopModel model(base.chief, base.closed_loop);
    const governor::TerminalCertificate cert(model, base.certificate);
    const learn::PredictorModel pm =
        io::ReadModel(std::string(LTSG_SOURCE_DIR) + "/models/" + name, &base);
    const long horizon = model.horizon_steps();
    for (const char* gov : {"tsg", "ltsg"}) {
      for (int budget : {0, 1, 2, 4}) {
        config::Scenario sc = base;
        sc.tsg.max_prediction_steps = budget * horizon;
        std::vector<Run> results(static_cast<std::size_t>(runs));
        std::atomic<int> next{0};
        std::vector<std::thread> pool;
        for (int t = 0; t < jobs; ++t) {
          pool.emplace_back([&] {
            for (int i = next++; i < runs; i = next++) {
              results[static_cast<std::size_t>(i)] =
                  Fly(sc, model, cert, std::strcmp(gov, "ltsg") == 0 ? &pm : nullptr, seed,
                      static_cast<std::uint64_t>(i));
            }
          });
        }
        for (auto& t : pool) t.join();
        std::vector<long> steps;
        std::vector<double> times;
        int ok = 0, flagged = 0, docked = 0;
        long viol = 0, limited = 0;
        double dock_sum = 0.0, dv_sum = 0.0;
        for (const Run& r : results) {
          steps.insert(steps.end(), r.steps.begin(), r.steps.end());
          times.insert(times.end(), r.time_s.begin(), r.time_s.end());
          ok += r.success ? 1 : 0;
          viol += r.violations;
          flagged += r.flagged ? 1 : 0;
          limited += r.budget_limited;
          if (r.dock_time_s) {
            ++docked;
            dock_sum += *r.dock_time_s;
          }
          dv_sum += r.delta_v_km_s;
        }
        const long steps_max = steps.empty() ? 0 : *std::max_element(steps.begin(), steps.end());
        const double time_max = times.empty() ? 0.0 : *std::max_element(times.begin(), times.end());
        const double dock_mean = docked ? dock_sum / docked : 0.0;
        fmt::print(
            "| {} | {} | {} | {} / {} | {} | {} | {} | {} / {} | {:.3f} / {:.3f} | {:.1f} | "
            "{:.4f} |\n",
            name, gov, budget == 0 ? std::string("none") : std::to_string(budget), ok, runs, viol,
            flagged, limited, Quantile(steps, 0.99), steps_max, 1e3 * Quantile(times, 0.99),
            1e3 * time_max, dock_mean, dv_sum / runs);
        std::fflush(stdout);
        rows.push_back({{"orbit", name},
                        {"governor", gov},
                        {"budget_horizons", budget},
                        {"max_prediction_steps", sc.tsg.max_prediction_steps},
                        {"horizon_steps", horizon},
                        {"runs", runs},
                        {"seed", seed},
                        {"success", ok},
                        {"violations", viol},
                        {"flagged_runs", flagged},
                        {"budget_limited_updates", limited},
                        {"active_updates", steps.size()},
                        {"update_steps_p99", Quantile(steps, 0.99)},
                        {"update_steps_max", steps_max},
                        {"update_time_p99_s", Quantile(times, 0.99)},
                        {"update_time_max_s", time_max},
                        {"dock_time_mean_s", dock_mean},
                        {"delta_v_mean_km_s", dv_sum / runs}});
      }
    }
  }
  std::ofstream(out) << rows.dump(2) << "\n";
  fmt::print("written to {}\n", out);
  return 0;
}

// SPDX-License-Identifier: MIT
#include "printing.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>

#include "ltsg/io/campaign_summary.hpp"
#include "ltsg/mpc/linear_program.hpp"

namespace ltsg::apps {

void PrintMission(const config::Scenario& sc,
                  std::uint64_t seed,
                  std::optional<std::uint64_t> run_index,
                  const std::string& gov,
                  const sim::MissionResult& r,
                  const std::string& out_dir) {
  const std::string start =
      run_index ? fmt::format("dispersed draw {} of seed {}", *run_index, seed) : "nominal";
  fmt::print("ltsg simulate: {} (governor {}, {} start)\n", sc.name, gov, start);
  fmt::print("  status           {} ({})\n", sim::ToString(r.status), r.message);
  const bool shift = gov != "none" && gov != "mpc";  // a time-shift governor
  if (shift) {
    fmt::print("  assurance        {}\n",
               r.flagged()
                   ? fmt::format("FLAGGED: {} updates had no verified shift", r.unverified_updates)
                   : std::string("every shift flown was verified one horizon ahead"));
  }
  if (shift) {
    fmt::print("  initial shift    {:.4f} s (closest point {:.4f} s at {:.3f} km)\n",
               r.t_back_initial_s, r.initial_shift.closest_shift_s,
               r.initial_shift.closest_distance_km);
  }
  if (shift)  // dock_time_s: when the shift reached 0 (the Deputy then tracks the Chief itself)
    fmt::print("  shift at zero    {}\n",
               r.dock_time_s ? fmt::format("{:.1f} s (t_back = 0 from then on)", *r.dock_time_s)
                             : "never");
  fmt::print(
      "  contact          {}\n",
      r.contact_time_s ? fmt::format("{:.1f} s (soft contact)", *r.contact_time_s) : "never");
  fmt::print("  final state      {:.3e} km, {:.3e} km/s from the Chief\n", r.final_distance_km,
             r.final_rel_speed_km_s);
  auto max_or_dash = [](const std::optional<double>& v) {
    return v ? fmt::format("{:.3e}", *v) : std::string("-");
  };
  fmt::print("  violations       {} (max h1 {}, h2 {} km/s^2, h3 {} km/s)\n", r.violations,
             max_or_dash(r.max_h1), max_or_dash(r.max_h2_km_s2), max_or_dash(r.max_h3_km_s));
  fmt::print("  delta-V          {:.4f} km/s\n", r.delta_v_km_s);
  if (r.active_updates > 0) {
    fmt::print("  active updates   {} (bisection {}, avoided {:.1f} %)\n", r.active_updates,
               r.bisection_updates, 100.0 * r.bisections_avoided());
    fmt::print("  predictions      {} ({:.2f} per update, {:.1f} steps each)\n", r.predictions,
               static_cast<double>(r.predictions) / static_cast<double>(r.active_updates),
               r.predictions
                   ? static_cast<double>(r.prediction_steps) / static_cast<double>(r.predictions)
                   : 0.0);
    const long rejected = r.predictions - r.accepted_predictions;
    const double accepted = std::max<double>(1.0, static_cast<double>(r.accepted_predictions));
    fmt::print(
        "  verification     {}: {} accepted ({:.0f} steps each, saturated for {:.0f}, {} "
        "certified early), {} rejected ({:.0f} steps each)\n",
        governor::ToString(sc.tsg.verification), r.accepted_predictions,
        static_cast<double>(r.accepted_steps) / accepted,
        static_cast<double>(r.accepted_saturated_steps) / accepted, r.certified_predictions,
        rejected,
        rejected ? static_cast<double>(r.rejected_steps) / static_cast<double>(rejected) : 0.0);
    fmt::print("  update time      mean {:.3f} ms, max {:.3f} ms (largest update {} steps)\n",
               1e3 * r.update_time_mean_s, 1e3 * r.update_time_max_s, r.update_steps_max);
    fmt::print(
        "  kept shifts      verified one horizon ahead by {} steps of extension; {} "
        "updates at t_back = 0 kept it verified\n",
        r.extension_steps, r.maintenance_updates);
    if (gov == "ltsg") {
      fmt::print(
          "  learned shifts   {} verified, {} rejected, {} unchanged, {} held (window "
          "filling); initial shift {}\n",
          r.learned_verified, r.learned_rejected, r.learned_unchanged, r.learned_held,
          r.initial_shift.learned ? "predicted" : "searched");
      if (r.extrapolated_verified + r.extrapolated_rejected > 0) {
        fmt::print("  extrapolated     {} verified, {} rejected\n", r.extrapolated_verified,
                   r.extrapolated_rejected);
      }
      if (r.lane_closer_verified + r.lane_farther_verified > 0) {
        fmt::print("  lanes            {} flown closer to 0 than proposed, {} farther\n",
                   r.lane_closer_verified, r.lane_farther_verified);
      }
      if (r.ladder_verified + r.ladder_rejected > 0) {
        fmt::print("  ladder           {} verified, {} rejected\n", r.ladder_verified,
                   r.ladder_rejected);
      }
      const double n = static_cast<double>(r.active_updates);
      fmt::print(
          "  time per update  inference {:.3f} ms, verification {:.3f} ms, bisection "
          "{:.3f} ms\n",
          1e3 * r.inference_time_sum_s / n, 1e3 * r.verification_time_sum_s / n,
          1e3 * r.bisection_time_sum_s / n);
    }
  }
  if (r.lp_solves > 0) {
    fmt::print(
        "  plans            {} LPs ({} columns, {} rows), {:.1f} iterations each, worst {}\n",
        r.lp_solves, mpc::kColsPerStep * sc.mpc.horizon,
        mpc::RowsPerStep(sc.mpc.cone_faces) * sc.mpc.horizon,
        static_cast<double>(r.lp_iterations) / static_cast<double>(r.lp_solves),
        r.lp_iterations_max);
    fmt::print("  plan time        mean {:.3f} ms, max {:.3f} ms\n", 1e3 * r.update_time_mean_s,
               1e3 * r.update_time_max_s);
    fmt::print(
        "  plan failures    {} infeasible ({} flew the relaxed plan), {} at the iteration "
        "limit, {} abandoned: {} updates flew the fallback; {} outside the linearization's "
        "range\n",
        r.lp_infeasible, r.lp_relaxed, r.lp_iteration_limit, r.lp_failed, r.plan_fallbacks,
        r.outside_linearization);
  }
  if (sc.tsg.max_prediction_steps > 0 && shift) {
    fmt::print(
        "  budget           {} prediction steps per update: {} updates ran out and kept the "
        "best shift verified so far\n",
        sc.tsg.max_prediction_steps, r.budget_limited_updates);
  }
  if (r.unverified_updates > 0) {
    fmt::print("  NO VERIFIED SHIFT {} updates flagged, the first at t = {:.1f} s{}\n",
               r.unverified_updates, r.first_unverified_time_s.value_or(0.0),
               r.predicted_violation_time_s
                   ? fmt::format(" (violation predicted at t = {:.1f} s, {:.1f} s ahead)",
                                 *r.predicted_violation_time_s,
                                 *r.predicted_violation_time_s - *r.first_unverified_time_s)
                   : std::string());
  }
  if (r.post_capture_violations > 0) {
    fmt::print("  after capture    {} steps would violate h1/h3 (the vehicles are docked)\n",
               r.post_capture_violations);
  }
  if (r.reanchors > 0) {
    fmt::print("  re-anchoring     {} times, {:.3f} ms in total, model phase moved by up to {} s\n",
               r.reanchors, 1e3 * r.reanchor_time_s,
               static_cast<double>(r.reanchor_max_offset_steps) * sc.closed_loop.dt_s);
  }
  fmt::print("  outputs          {}/\n", out_dir);
}

void PrintComparison(const std::vector<run::FlownMission>& flown) {
  fmt::print("\ncomparison (same initial state)\n  {:<26}", "");
  for (const auto& f : flown) fmt::print("{:>14}", f.label.governor);
  fmt::print("\n");
  auto row = [&](const char* name, auto value) {
    fmt::print("  {:<26}", name);
    for (const auto& f : flown) fmt::print("{:>14}", value(f.result));
    fmt::print("\n");
  };
  using R = sim::MissionResult;
  row("status", [](const R& r) { return std::string(sim::ToString(r.status)); });
  row("violations", [](const R& r) { return std::to_string(r.violations); });
  row("unverified updates", [](const R& r) { return std::to_string(r.unverified_updates); });
  row("shift at zero (s)", [](const R& r) {
    return r.dock_time_s && r.active_updates > 0 ? fmt::format("{:.1f}", *r.dock_time_s) : "-";
  });
  row("contact time (s)", [](const R& r) {
    return r.contact_time_s ? fmt::format("{:.1f}", *r.contact_time_s) : "never";
  });
  row("delta-V (km/s)", [](const R& r) { return fmt::format("{:.4f}", r.delta_v_km_s); });
  row("active updates", [](const R& r) { return std::to_string(r.active_updates); });
  row("bisection updates", [](const R& r) { return std::to_string(r.bisection_updates); });
  row("bisections avoided (%)", [](const R& r) {
    return r.active_updates > 0 ? fmt::format("{:.1f}", 100.0 * r.bisections_avoided()) : "-";
  });
  row("LP solves (iterations)", [](const R& r) {
    return r.lp_solves > 0 ? fmt::format("{} ({})", r.lp_solves, r.lp_iterations) : "-";
  });
  row("predictions", [](const R& r) { return std::to_string(r.predictions); });
  auto timed = [](const R& r) { return r.active_updates > 0 || r.lp_solves > 0; };
  row("update mean (ms)", [&](const R& r) {
    return timed(r) ? fmt::format("{:.3f}", 1e3 * r.update_time_mean_s) : "-";
  });
  row("update max (ms)", [&](const R& r) {
    return timed(r) ? fmt::format("{:.3f}", 1e3 * r.update_time_max_s) : "-";
  });
}

// The campaign's summary as a table, one column per governor (as simulate's comparison).
void PrintCampaignSummary(const std::string& dir) {
  const record::CampaignSummary s =
      io::ReadCampaignSummary((std::filesystem::path(dir) / "summary.json").string());
  fmt::print("\n{} runs of {} (seed {}), {} drawn, {} rejected by the feasibility filter\n  {:<28}",
             s.runs, s.scenario, s.seed, s.drawn, s.rejected, "");
  for (const record::GovernorSummary& g : s.governors) fmt::print("{:>22}", g.governor);
  fmt::print("\n");
  using G = record::GovernorSummary;
  auto row = [&](const std::string& name, auto value) {
    fmt::print("  {:<32}", name);
    for (const G& g : s.governors) fmt::print("{:>22}", value(g));
    fmt::print("\n");
  };
  auto ms = [](double v) { return fmt::format("{:.3f}", 1e3 * v); };
  // One row per percentile of `p`, in `format` after scaling by `scale`.
  auto percentile_rows = [&](const std::string& label, std::optional<record::Percentiles> G::*p,
                             auto format) {
    for (auto [name, q] :
         {std::pair{"p50", &record::Percentiles::p50}, std::pair{"p95", &record::Percentiles::p95},
          std::pair{"p99", &record::Percentiles::p99}, std::pair{"max", &record::Percentiles::max}})
      row(fmt::format(fmt::runtime(label), name),
          [&, q = q](const G& g) { return (g.*p) ? format((*(g.*p)).*q) : std::string("-"); });
  };
  row("successes", [](const G& g) { return fmt::format("{} / {}", g.successes, g.runs); });
  row("success rate, Wilson 95 %", [](const G& g) {
    return fmt::format("[{:.1f}, {:.1f}] %", 100.0 * g.success_rate_wilson95.first,
                       100.0 * g.success_rate_wilson95.second);
  });
  row("violations (steps)", [](const G& g) { return std::to_string(g.violations_total); });
  row("unverified updates", [](const G& g) { return std::to_string(g.totals.unverified_updates); });
  row("delta-V mean (km/s)", [](const G& g) { return fmt::format("{:.4f}", g.delta_v_mean_km_s); });
  auto km_s = [](double v) { return fmt::format("{:.4f}", v); };
  percentile_rows("delta-V {} (km/s)", &G::delta_v_km_s_percentiles, km_s);
  row("contact time mean (s)", [](const G& g) {
    return g.contact_time_s_percentiles ? fmt::format("{:.0f}", g.contact_time_mean_s) : "-";
  });
  percentile_rows("contact time {} (s)", &G::contact_time_s_percentiles,
                  [](double v) { return fmt::format("{:.0f}", v); });
  row("bisections avoided (%)", [](const G& g) {
    return g.totals.active_updates > 0 ? fmt::format("{:.1f}", 100.0 * g.bisections_avoided)
                                       : std::string("-");
  });
  row("LP iterations mean (worst)", [](const G& g) {
    return g.totals.lp_solves > 0 ? fmt::format("{:.1f} ({})",
                                                static_cast<double>(g.totals.lp_iterations) /
                                                    static_cast<double>(g.totals.lp_solves),
                                                g.totals.lp_iterations_max)
                                  : std::string("-");
  });
  row("plan fallbacks", [](const G& g) {
    return g.totals.lp_solves > 0 ? std::to_string(g.totals.plan_fallbacks) : std::string("-");
  });
  row("update mean (ms)", [&](const G& g) {
    return g.totals.active_updates + g.totals.lp_solves > 0 ? ms(g.update_time_mean_s)
                                                            : std::string("-");
  });
  percentile_rows("update {} (ms)", &G::update_time_s_percentiles, ms);
  percentile_rows("worst update of a run {} (ms)", &G::update_time_max_s_percentiles, ms);
  fmt::print("  results_sha256 {}\n", s.results_sha256);
  fmt::print(
      "campaign written to {}/ (results.h5, runs.csv, failures.csv, summary.json, manifest.json)\n",
      dir);
}

}  // namespace ltsg::apps

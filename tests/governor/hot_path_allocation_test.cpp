// SPDX-License-Identifier: MIT
// The hot path allocates nothing (architecture.md): the closed-loop prediction, a TSG and an
// L-TSG update, and the predictor's Observe / Predict with both networks. This binary replaces
// the global operator new to count heap allocations while the code under test runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <memory>
#include <new>
#include <tuple>
#include <vector>

#include "ltsg/config/scenario.hpp"
#include "ltsg/governor/hybrid_governor.hpp"
#include "ltsg/governor/prediction.hpp"
#include "ltsg/governor/shift_governor.hpp"
#include "ltsg/governor_c.h"
#include "ltsg/io/model_file.hpp"
#include "ltsg/learn/network_predictor.hpp"
#include "ltsg/run/export_governor.hpp"
#include "ltsg/run/scenario_options.hpp"
#include "ltsg/sim/dispersion.hpp"
#include "testing/fixtures.hpp"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

// Not inlined: GCC would otherwise pair the inlined free() with the caller's new expression and
// warn (-Wmismatched-new-delete), although these operators are the matching pair.
[[gnu::noinline]] void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](std::size_t n) { return operator new(n); }
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace ltsg {
namespace {

// Keeps the compiler from eliding an allocation.
void Sink(std::unique_ptr<std::vector<double>> p) {
  static volatile double sink = 0.0;
  sink = sink + (*p)[0];
}

// Heap allocations made by f().
template <typename F>
long Allocations(F&& f) {
  g_allocations = 0;
  g_counting = true;
  f();
  g_counting = false;
  return g_allocations.load();
}

TEST(HotPath, TheCounterSeesAllocations) {
  EXPECT_EQ(Allocations([] { Sink(std::make_unique<std::vector<double>>(10)); }), 2);
}

TEST(HotPath, PredictionAllocatesNothing) {
  for (const char* name : {"leo", "molniya"}) {
    const governor::ClosedLoopModel& model = testing::ShippedModel(name);
    const governor::TerminalCertificate& cert = testing::ShippedCertificate(name);
    const State x0 = testing::NominalDeputy(name);
    long steps = 0;
    const long n = Allocations([&] {
      for (double s : {-1.0, -0.1, 0.0}) {
        steps += governor::PredictClosedLoop(model, 0, x0, s, &cert).steps;
        steps += governor::PredictClosedLoop(model, 0, x0, s, nullptr).steps;
      }
    });
    EXPECT_EQ(n, 0) << name;
    EXPECT_GT(steps, 1000) << name;  // it did run
  }
}

TEST(HotPath, TsgUpdatesAllocateNothing) {
  const governor::ClosedLoopModel& model = testing::ShippedModel("leo");
  const config::Scenario& sc = testing::ShippedScenario("leo");
  governor::TsgGovernor gov(model, sc.tsg, &testing::ShippedCertificate("leo"));
  State x = testing::NominalDeputy("leo");
  ASSERT_TRUE(gov.Initialize(0, x).feasible);
  const double t0 = gov.t_back_s();
  long extension_steps = 0;
  const long n = Allocations([&] {
    for (long k = 0; k <= 50; ++k) {
      if (k > 0 && k % 10 == 0) extension_steps += gov.Update(k, x).extension_steps;
      x = model.Propagate(x, model.Control(k, x, gov.t_back_s()));
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_GE(gov.t_back_s(), t0);
  EXPECT_GT(extension_steps, 0);  // the kept shift's prediction was followed too
}

// The C API on a governor file (docs/flight.md): after create and initialize, the loop's calls
// (update, control, shift, finished, propagate) allocate nothing, TSG and L-TSG.
TEST(HotPath, TheCInterfacesLoopAllocatesNothing) {
  for (const char* name : {"tsg", "ltsg"}) {
    run::ExportGovernorOptions o;
    o.governor = name;
    const std::vector<std::uint8_t> file =
        run::ExportGovernor(testing::ShippedScenario("leo"), o).bytes;
    ltsg_governor* g = nullptr;
    char message[256];
    ASSERT_EQ(
        ltsg_governor_create_from_memory(file.data(), file.size(), &g, message, sizeof message),
        LTSG_OK)
        << message;
    ltsg_info info;
    ltsg_governor_info(g, &info);
    double x[6], next[6], u[3];
    std::copy(info.deputy0, info.deputy0 + 6, x);
    ltsg_initial init;
    ASSERT_EQ(ltsg_governor_initialize(g, 0, x, &init), LTSG_OK);
    ASSERT_TRUE(init.feasible);
    long updates = 0;
    const long n = Allocations([&] {
      for (std::int64_t k = 0; k <= 300; ++k) {
        if (k > 0 && k % info.update_every_steps == 0 && !ltsg_governor_finished(g)) {
          ltsg_update r;
          if (ltsg_governor_update(g, k, x, &r) == LTSG_OK) ++updates;
        }
        ltsg_governor_control(g, k, x, u, nullptr);
        ltsg_governor_propagate(g, x, u, next);
        std::copy(next, next + 6, x);
      }
    });
    EXPECT_EQ(n, 0) << name;
    EXPECT_EQ(updates, 30) << name;
    ltsg_governor_destroy(g);
  }
}

TEST(HotPath, UpdatesOnANonFiniteStateAllocateNothing) {
  const governor::ClosedLoopModel& model = testing::ShippedModel("leo");
  const config::Scenario& sc = testing::ShippedScenario("leo");
  const learn::PredictorModel m = io::ReadModel(testing::SourcePath("models/leo"), &sc);
  learn::NetworkPredictor predictor(m);
  governor::TsgGovernor tsg(model, sc.tsg, &testing::ShippedCertificate("leo"));
  governor::HybridGovernor hybrid(model, predictor, run::HybridOptionsOf(sc),
                                  &testing::ShippedCertificate("leo"));
  for (governor::ShiftGovernor* gov :
       std::initializer_list<governor::ShiftGovernor*>{&tsg, &hybrid}) {
    State x = testing::NominalDeputy("leo");
    ASSERT_TRUE(gov->Initialize(0, x).feasible);
    x[4] = std::numeric_limits<double>::quiet_NaN();
    bool unverified = true;
    const long n = Allocations([&] {
      for (long k = 10; k <= 10L * (m.max_window() + 3); k += 10)
        unverified = unverified && gov->Update(k, x).unverified;
    });
    EXPECT_EQ(n, 0);
    EXPECT_TRUE(unverified);
  }
}

TEST(HotPath, PredictorsAndHybridUpdatesAllocateNothing) {
  for (const auto& [dir, name, precision] :
       {std::tuple{"leo", "leo", learn::Precision::kDouble},
        std::tuple{"leo", "leo", learn::Precision::kSingle},
        std::tuple{"molniya", "molniya", learn::Precision::kSingle},
        std::tuple{"molniya-mlp", "molniya", learn::Precision::kDouble}}) {
    const config::Scenario& sc = testing::ShippedScenario(name);
    const learn::PredictorModel m =
        io::ReadModel(testing::SourcePath(std::string("models/") + dir), &sc);
    const governor::ClosedLoopModel& model = testing::ShippedModel(name);
    const State x0 = testing::NominalDeputy(name);
    learn::InferenceOptions inference;
    inference.precision = precision;
    learn::NetworkPredictor predictor(m, inference);
    int available = 0;
    long n = Allocations([&] {
      for (int k = 0; k < m.max_window() + 3; ++k) {
        predictor.Observe(10.0 * k, model.ChiefAt(10 * k), x0, -1.0);
        available += predictor.Predict().available ? 1 : 0;
      }
    });
    EXPECT_EQ(n, 0) << dir;
    EXPECT_GT(available, 0) << dir;
    for (const int lanes : {1, 4}) {  // one proposal; candidates and ladders in lanes
      learn::NetworkPredictor p2(m, inference);
      governor::HybridOptions o = run::HybridOptionsOf(sc);
      o.lanes = lanes;
      governor::HybridGovernor gov(model, p2, o, &testing::ShippedCertificate(name));
      State x = x0;
      ASSERT_TRUE(gov.Initialize(0, x).feasible) << dir;
      n = Allocations([&] {
        for (long k = 0; k <= 10L * (m.max_window() + 3); ++k) {
          if (k > 0 && k % 10 == 0) gov.Update(k, x);
          x = model.Propagate(x, model.Control(k, x, gov.t_back_s()));
        }
      });
      EXPECT_EQ(n, 0) << dir << ", " << lanes << " lanes";
    }
  }
}

}  // namespace
}  // namespace ltsg

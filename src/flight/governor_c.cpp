// SPDX-License-Identifier: MIT
// The C interface (include/ltsg/governor_c.h) over flight::FlightGovernor: nothing thrown across
// the boundary, nothing allocated after create and initialize.
#include "ltsg/governor_c.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "ltsg/flight/governor_file.hpp"

struct ltsg_governor {
  std::unique_ptr<ltsg::flight::FlightGovernor> impl;
  bool initialized = false;
};

namespace {

using ltsg::State;

void Message(char* out, std::size_t size, const std::string& text) {
  if (out == nullptr || size == 0) return;
  std::snprintf(out, size, "%s", text.c_str());
}

bool ReadState(const double* x, State* s) {
  if (x == nullptr) return false;
  for (int i = 0; i < 6; ++i) (*s)[i] = x[i];
  return true;
}

// Runs f, turning an exception (never expected) into LTSG_ERROR_INTERNAL.
template <typename F>
ltsg_status Guard(F&& f) {
#if defined(__cpp_exceptions)
  try {
    return f();
  } catch (...) {
    return LTSG_ERROR_INTERNAL;
  }
#else
  return f();
#endif
}

ltsg_status Create(const std::uint8_t* data,
                   std::size_t size,
                   const std::string& source,
                   ltsg_governor** out,
                   char* message,
                   std::size_t message_size) {
  std::string why;
  std::unique_ptr<ltsg::flight::FlightGovernor> g =
      ltsg::flight::FlightGovernor::Load(data, size, &why);
  if (!g) {
    Message(message, message_size, source + ": " + why);
    return why.rfind("checksum", 0) == 0 ? LTSG_ERROR_CHECKSUM : LTSG_ERROR_FORMAT;
  }
  *out = new ltsg_governor{std::move(g), false};
  Message(message, message_size, "");
  return LTSG_OK;
}

}  // namespace

extern "C" {

ltsg_status ltsg_governor_create(const char* path,
                                 ltsg_governor** out,
                                 char* message,
                                 size_t message_size) {
  if (out == nullptr) return LTSG_ERROR_ARGUMENT;
  *out = nullptr;
  if (path == nullptr) {
    Message(message, message_size, "no file name given");
    return LTSG_ERROR_ARGUMENT;
  }
  return Guard([&] {
    std::FILE* f = std::fopen(path, "rb");
    if (f == nullptr) {
      Message(message, message_size, std::string(path) + ": cannot open: " + std::strerror(errno));
      return LTSG_ERROR_IO;
    }
    std::vector<std::uint8_t> bytes;
    std::uint8_t buf[65536];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) bytes.insert(bytes.end(), buf, buf + n);
    const bool failed = std::ferror(f) != 0;
    std::fclose(f);
    if (failed) {
      Message(message, message_size, std::string(path) + ": read error");
      return LTSG_ERROR_IO;
    }
    return Create(bytes.data(), bytes.size(), path, out, message, message_size);
  });
}

ltsg_status ltsg_governor_create_from_memory(
    const void* data, size_t size, ltsg_governor** out, char* message, size_t message_size) {
  if (out == nullptr) return LTSG_ERROR_ARGUMENT;
  *out = nullptr;
  if (data == nullptr) {
    Message(message, message_size, "no data given");
    return LTSG_ERROR_ARGUMENT;
  }
  return Guard([&] {
    return Create(static_cast<const std::uint8_t*>(data), size, "(memory)", out, message,
                  message_size);
  });
}

void ltsg_governor_destroy(ltsg_governor* governor) { delete governor; }

ltsg_status ltsg_governor_info(const ltsg_governor* governor, ltsg_info* out) {
  if (governor == nullptr || out == nullptr) return LTSG_ERROR_ARGUMENT;
  const ltsg::flight::FlightGovernor& g = *governor->impl;
  const ltsg::governor::ClosedLoopModel& m = g.model();
  *out = ltsg_info{};
  out->kind = g.kind() == ltsg::flight::GovernorKind::kLtsg ? 1 : 0;
  out->dt_s = m.dt_s();
  out->period_s = m.period_s();
  out->horizon_steps = m.horizon_steps();
  out->shift_sign = m.shift_sign();
  out->max_prediction_steps = g.options().tsg.max_prediction_steps;
  for (int i = 0; i < 6; ++i) out->deputy0[i] = g.mission().deputy0[i];
  out->update_every_steps = g.mission().update_every_steps;
  out->total_steps = g.mission().total_steps;
  out->crc32 = g.crc32();
  return LTSG_OK;
}

ltsg_status ltsg_governor_initialize(ltsg_governor* governor,
                                     int64_t step,
                                     const double deputy_eci[6],
                                     ltsg_initial* out) {
  State x;
  if (governor == nullptr || out == nullptr || step < 0 || !ReadState(deputy_eci, &x))
    return LTSG_ERROR_ARGUMENT;
  return Guard([&] {
    const ltsg::governor::InitialShiftSummary s =
        governor->impl->governor().Initialize(static_cast<long>(step), x);
    *out = ltsg_initial{};
    out->feasible = s.feasible ? 1 : 0;
    out->learned = s.learned ? 1 : 0;
    out->t_back_s = s.feasible ? s.t_back_s : 0.0;
    out->predictions = s.predictions;
    out->steps = s.steps;
    std::snprintf(out->message, sizeof out->message, "%s", s.feasible ? "" : s.message.c_str());
    governor->initialized = s.feasible;
    return LTSG_OK;
  });
}

ltsg_status ltsg_governor_update(ltsg_governor* governor,
                                 int64_t step,
                                 const double deputy_eci[6],
                                 ltsg_update* out) {
  State x;
  if (governor == nullptr || out == nullptr || step < 0 || !ReadState(deputy_eci, &x))
    return LTSG_ERROR_ARGUMENT;
  if (!governor->initialized) return LTSG_ERROR_STATE;
  return Guard([&] {
    ltsg::governor::ShiftGovernor& g = governor->impl->governor();
    const ltsg::governor::UpdateSummary s = g.Update(static_cast<long>(step), x);
    out->t_back_s = s.t_back_s;
    out->t_back_prev_s = s.t_back_prev_s;
    out->termination = static_cast<int32_t>(s.termination);
    out->learned = static_cast<int32_t>(s.learned);
    out->flags = (s.unverified ? LTSG_FLAG_UNVERIFIED : 0u) |
                 (s.budget_limited ? LTSG_FLAG_BUDGET_LIMITED : 0u) |
                 (s.ran_bisection ? LTSG_FLAG_RAN_BISECTION : 0u) |
                 (g.finished() ? LTSG_FLAG_FINISHED : 0u);
    out->predictions = s.predictions;
    out->steps = s.steps;
    out->extension_steps = s.extension_steps;
    out->verified_until = s.verified_until_step ? *s.verified_until_step : -1;
    out->violation_step = s.predicted_violation_step ? *s.predicted_violation_step : -1;
    return LTSG_OK;
  });
}

double ltsg_governor_shift(const ltsg_governor* governor) {
  return governor == nullptr ? std::nan("") : governor->impl->governor().t_back_s();
}

int ltsg_governor_finished(const ltsg_governor* governor) {
  return governor != nullptr && governor->initialized && governor->impl->governor().finished();
}

ltsg_status ltsg_governor_control(const ltsg_governor* governor,
                                  int64_t step,
                                  const double deputy_eci[6],
                                  double u_km_s2[3],
                                  double target_eci[6]) {
  State x;
  if (governor == nullptr || u_km_s2 == nullptr || step < 0 || !ReadState(deputy_eci, &x))
    return LTSG_ERROR_ARGUMENT;
  const ltsg::flight::FlightGovernor& g = *governor->impl;
  State xv;
  const ltsg::Vector3 u =
      g.model().Control(static_cast<long>(step), x, g.governor().t_back_s(), &xv);
  for (int i = 0; i < 3; ++i) u_km_s2[i] = u[i];
  if (target_eci != nullptr)
    for (int i = 0; i < 6; ++i) target_eci[i] = xv[i];
  return LTSG_OK;
}

ltsg_status ltsg_governor_chief(const ltsg_governor* governor, int64_t step, double chief_eci[6]) {
  if (governor == nullptr || chief_eci == nullptr || step < 0) return LTSG_ERROR_ARGUMENT;
  const State c = governor->impl->model().ChiefAt(static_cast<long>(step));
  for (int i = 0; i < 6; ++i) chief_eci[i] = c[i];
  return LTSG_OK;
}

ltsg_status ltsg_governor_propagate(const ltsg_governor* governor,
                                    const double deputy_eci[6],
                                    const double u_km_s2[3],
                                    double next_eci[6]) {
  State x;
  if (governor == nullptr || u_km_s2 == nullptr || next_eci == nullptr ||
      !ReadState(deputy_eci, &x))
    return LTSG_ERROR_ARGUMENT;
  const ltsg::Vector3 u(u_km_s2[0], u_km_s2[1], u_km_s2[2]);
  const State n = governor->impl->model().Propagate(x, u);
  for (int i = 0; i < 6; ++i) next_eci[i] = n[i];
  return LTSG_OK;
}

const char* ltsg_status_string(ltsg_status status) {
  switch (status) {
    case LTSG_OK:
      return "ok";
    case LTSG_ERROR_ARGUMENT:
      return "invalid argument";
    case LTSG_ERROR_IO:
      return "cannot read the file";
    case LTSG_ERROR_FORMAT:
      return "not a valid governor file";
    case LTSG_ERROR_CHECKSUM:
      return "checksum mismatch";
    case LTSG_ERROR_STATE:
      return "not initialized";
    case LTSG_ERROR_INTERNAL:
      return "internal error";
  }
  return "unknown status";
}

}  // extern "C"

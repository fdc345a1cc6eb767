/* SPDX-License-Identifier: MIT */
/* A flight loop in C99 around the governor file (docs/flight.md): load gov.bin, fly its reference
 * mission (the scenario's nominal start) with the governor's own plant model, and write every
 * decision as `ltsg simulate` writes decisions.csv, so the two compare as text.
 *
 *   fly_mission GOV.bin [DECISIONS.csv]     (default: decisions to stdout)
 *
 * Exit: 0 docked (t_back = 0 reached) with no unverified update, 1 otherwise, 2 bad input. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "ltsg/governor_c.h"

static const char* const kTermination[] = {"reached_zero", "improved", "unchanged", "recovered"};
static const char* const kLearned[] = {"not_used", "held", "unchanged", "verified", "rejected"};

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    fprintf(stderr, "usage: %s GOV.bin [DECISIONS.csv]\n", argv[0]);
    return 2;
  }
  char message[256];
  ltsg_governor* gov = NULL;
  ltsg_status status = ltsg_governor_create(argv[1], &gov, message, sizeof message);
  if (status != LTSG_OK) {
    fprintf(stderr, "%s (%s)\n", message, ltsg_status_string(status));
    return 2;
  }
  FILE* out = argc == 3 ? fopen(argv[2], "w") : stdout;
  if (out == NULL) {
    perror(argv[2]);
    ltsg_governor_destroy(gov);
    return 2;
  }
  ltsg_info info;
  ltsg_governor_info(gov, &info);

  double x[6];
  memcpy(x, info.deputy0, sizeof x);
  ltsg_initial init;
  ltsg_governor_initialize(gov, 0, x, &init);
  if (!init.feasible) {
    fprintf(stderr, "no feasible initial shift: %s\n", init.message);
    ltsg_governor_destroy(gov);
    return 1;
  }
  fprintf(out,
          "step,t_back_s,termination,learned,bisection,unverified,budget_limited,"
          "predictions,steps\n");
  fprintf(out, "0,%.17g,initial,%s,0,0,0,%d,%lld\n", init.t_back_s,
          init.learned ? "verified" : "not_used", (int)init.predictions, (long long)init.steps);

  long long unverified = 0, zero_at = init.t_back_s == 0.0 ? 0 : -1;
  for (int64_t k = 0; k < info.total_steps; ++k) {
    if (k > 0 && k % info.update_every_steps == 0 && !ltsg_governor_finished(gov)) {
      ltsg_update u;
      if (ltsg_governor_update(gov, k, x, &u) != LTSG_OK) {
        fprintf(stderr, "update at step %lld failed\n", (long long)k);
        break;
      }
      if (u.flags & LTSG_FLAG_UNVERIFIED) ++unverified;
      if (u.t_back_s == 0.0 && zero_at < 0) zero_at = k;
      /* Rows are the active updates: an update that only keeps t_back = 0 is not listed. */
      if (!(u.t_back_prev_s == 0.0 && u.t_back_s == 0.0))
        fprintf(
            out, "%lld,%.17g,%s,%s,%d,%d,%d,%d,%lld\n", (long long)k, u.t_back_s,
            kTermination[u.termination], kLearned[u.learned],
            (u.flags & LTSG_FLAG_RAN_BISECTION) ? 1 : 0, (u.flags & LTSG_FLAG_UNVERIFIED) ? 1 : 0,
            (u.flags & LTSG_FLAG_BUDGET_LIMITED) ? 1 : 0, (int)u.predictions, (long long)u.steps);
    }
    double u_km_s2[3], next[6];
    ltsg_governor_control(gov, k, x, u_km_s2, NULL);
    ltsg_governor_propagate(gov, x, u_km_s2, next);
    memcpy(x, next, sizeof x);
  }
  if (out != stdout) fclose(out);
  fprintf(stderr, "%s governor: t_back = 0 from step %lld, %lld unverified updates\n",
          info.kind == 1 ? "L-TSG" : "TSG", zero_at, unverified);
  ltsg_governor_destroy(gov);
  return zero_at >= 0 && unverified == 0 ? 0 : 1;
}

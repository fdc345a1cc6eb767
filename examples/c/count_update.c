/* SPDX-License-Identifier: MIT */
/* Flies a governor file's reference mission like fly_mission.c and brackets the initial search
 * and every update with a marker system call (number 23130, which no kernel implements: it
 * returns ENOSYS), so that an instruction counter outside the program (the qemu plugin
 * bench/qemu_insn_plugin.c) counts each one exactly. Prints one row per governor call:
 *   call,step,predictions,steps,extension_steps
 * docs/performance.md, "Instructions per update". */
#define _DEFAULT_SOURCE
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "ltsg/governor_c.h"

#define MARK(code) syscall(23130L, (long)(code))

int main(int argc, char** argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: %s GOV.bin\n", argv[0]);
    return 2;
  }
  char message[256];
  ltsg_governor* gov = NULL;
  if (ltsg_governor_create(argv[1], &gov, message, sizeof message) != LTSG_OK) {
    fprintf(stderr, "%s\n", message);
    return 2;
  }
  ltsg_info info;
  ltsg_governor_info(gov, &info);
  double x[6];
  memcpy(x, info.deputy0, sizeof x);
  ltsg_initial init;
  MARK(1);
  ltsg_governor_initialize(gov, 0, x, &init);
  MARK(2);
  if (!init.feasible) return 1;
  printf("call,step,predictions,steps,extension_steps\n");
  printf("initialize,0,%d,%lld,0\n", (int)init.predictions, (long long)init.steps);
  for (int64_t k = 0; k < info.total_steps; ++k) {
    if (k > 0 && k % info.update_every_steps == 0 && !ltsg_governor_finished(gov)) {
      ltsg_update u;
      MARK(1);
      ltsg_governor_update(gov, k, x, &u);
      MARK(2);
      printf("update,%lld,%d,%lld,%lld\n", (long long)k, (int)u.predictions, (long long)u.steps,
             (long long)u.extension_steps);
    }
    double u_km_s2[3], next[6];
    ltsg_governor_control(gov, k, x, u_km_s2, NULL);
    ltsg_governor_propagate(gov, x, u_km_s2, next);
    memcpy(x, next, sizeof x);
  }
  ltsg_governor_destroy(gov);
  return 0;
}

/* SPDX-License-Identifier: MIT */
/* LTSG_GOV: a core Flight System (cFS) style application around the governor's C API
 * (docs/flight.md, "Integrating it"). Messages it exchanges on the software bus: */
#ifndef LTSG_GOV_APP_H
#define LTSG_GOV_APP_H

#include <stdint.h>

#define LTSG_GOV_NAV_MID 0x1880u   /* in: navigation state, every control period */
#define LTSG_GOV_SHIFT_MID 0x0880u /* out: the shift and the update's verdict */

typedef struct {
  int64_t step;         /* control step k: t = k dt from the Chief's epoch */
  double deputy_eci[6]; /* km, km/s */
} LTSG_GOV_NavMsg_t;

typedef struct {
  int64_t step;
  double t_back_s;   /* the shift the guidance flies until the next update */
  double u_km_s2[3]; /* the DTLQ command for that shift */
  uint32_t flags;    /* LTSG_FLAG_*: UNVERIFIED is for the fault manager */
  int32_t termination;
  int32_t learned;
} LTSG_GOV_ShiftMsg_t;

#endif

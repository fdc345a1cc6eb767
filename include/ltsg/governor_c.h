/* SPDX-License-Identifier: MIT */
/* The time-shift governor from C (C99): load a governor file written offline by
 * `ltsg export-governor`, initialize once, update every P_TSG, read the shift and the flags.
 * docs/flight.md. Units: km, km/s, km/s^2, s; states are ECI [x y z vx vy vz].
 *
 * Contract: no function throws or aborts on bad input (a status is returned and, at creation,
 * a message written); ltsg_governor_create and ltsg_governor_initialize allocate, nothing else
 * does. One governor per vehicle; not thread-safe; different governors are independent. */
#ifndef LTSG_GOVERNOR_C_H
#define LTSG_GOVERNOR_C_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ltsg_governor ltsg_governor; /* opaque */

typedef enum ltsg_status {
  LTSG_OK = 0,
  LTSG_ERROR_ARGUMENT = 1, /* a null pointer, a non-finite input, a step < 0 */
  LTSG_ERROR_IO = 2,       /* the file cannot be opened or read */
  LTSG_ERROR_FORMAT = 3,   /* not a governor file, truncated, malformed, wrong version */
  LTSG_ERROR_CHECKSUM = 4, /* the CRC-32 does not match the contents */
  LTSG_ERROR_STATE = 5,    /* update before a feasible initialize */
  LTSG_ERROR_INTERNAL = 6  /* an unexpected failure inside (a message says which) */
} ltsg_status;

/* How an update ended (UpdateSummary::Termination). */
enum {
  LTSG_TERMINATION_REACHED_ZERO = 0, /* t_back = 0 verified */
  LTSG_TERMINATION_IMPROVED = 1,     /* a shift closer to 0 verified */
  LTSG_TERMINATION_UNCHANGED = 2,    /* the shift in force is kept */
  LTSG_TERMINATION_RECOVERED = 3     /* the shift in force failed; one farther from 0 verified */
};

/* What the learned predictor contributed (L-TSG; UpdateSummary::Learned). */
enum {
  LTSG_LEARNED_NOT_USED = 0,
  LTSG_LEARNED_HELD = 1,      /* window not full: the shift was held */
  LTSG_LEARNED_UNCHANGED = 2, /* the proposal clipped to the shift in force */
  LTSG_LEARNED_VERIFIED = 3,  /* a new shift proposed and verified */
  LTSG_LEARNED_REJECTED = 4   /* the proposal failed verification (or was not finite) */
};

/* Bits of ltsg_update.flags. */
#define LTSG_FLAG_UNVERIFIED 0x1u     /* no verified shift: the one in force is kept (SPEC 5) */
#define LTSG_FLAG_BUDGET_LIMITED 0x2u /* max_prediction_steps bound this update */
#define LTSG_FLAG_RAN_BISECTION 0x4u  /* the bisection ran (TSG always; L-TSG on fallback) */
#define LTSG_FLAG_FINISHED 0x8u       /* t_back = 0 verified for every later step */

typedef struct ltsg_update {
  double t_back_s;         /* the shift to fly from now on */
  double t_back_prev_s;    /* the shift in force before the update */
  int32_t termination;     /* LTSG_TERMINATION_* */
  int32_t learned;         /* LTSG_LEARNED_* */
  uint32_t flags;          /* LTSG_FLAG_* */
  int32_t predictions;     /* closed-loop predictions run */
  int64_t steps;           /* control steps simulated by them */
  int64_t extension_steps; /* steps spent keeping the shift in force verified */
  int64_t verified_until;  /* last verified step; -1: every later step (certified) or unknown */
  int64_t violation_step;  /* step of a predicted violation of the shift in force; -1: none */
} ltsg_update;

typedef struct ltsg_initial {
  int32_t feasible; /* 0: no feasible shift from this start (see message) */
  int32_t learned;  /* 1: the shift came from a verified prediction */
  double t_back_s;
  int32_t predictions;
  int64_t steps;
  char message[160]; /* why not feasible, "" otherwise */
} ltsg_initial;

typedef struct ltsg_info {
  int32_t kind;                 /* 0 TSG, 1 L-TSG */
  double dt_s;                  /* control period */
  double period_s;              /* the Chief's orbit period */
  int32_t horizon_steps;        /* steps of one prediction horizon (one period) */
  double shift_sign;            /* -1: -V-bar (t_back <= 0), +1: +V-bar */
  int64_t max_prediction_steps; /* work bound of one update (0: none) */
  /* The reference mission of the file (the scenario's nominal start), for replays. */
  double deputy0[6];
  int64_t update_every_steps;
  int64_t total_steps;
  uint32_t crc32; /* of the file's contents */
} ltsg_info;

/* Loads a governor file. On failure *out is NULL and `message` (if not NULL) holds the reason,
 * naming the file and the part of it at fault, truncated to message_size - 1 characters. */
ltsg_status ltsg_governor_create(const char* path,
                                 ltsg_governor** out,
                                 char* message,
                                 size_t message_size);
/* The same from bytes in memory (the caller keeps them; they are copied into tables). */
ltsg_status ltsg_governor_create_from_memory(
    const void* data, size_t size, ltsg_governor** out, char* message, size_t message_size);
void ltsg_governor_destroy(ltsg_governor* governor); /* NULL is allowed */

ltsg_status ltsg_governor_info(const ltsg_governor* governor, ltsg_info* out);

/* The initial shift search at control step `step` (t = step dt from the Chief's epoch). */
ltsg_status ltsg_governor_initialize(ltsg_governor* governor,
                                     int64_t step,
                                     const double deputy_eci[6],
                                     ltsg_initial* out);
/* One update at step `step` (call every update period while not finished). A non-finite state
 * is reported as an unverified update, never as an error. */
ltsg_status ltsg_governor_update(ltsg_governor* governor,
                                 int64_t step,
                                 const double deputy_eci[6],
                                 ltsg_update* out);

double ltsg_governor_shift(const ltsg_governor* governor); /* the shift in force, s */
int ltsg_governor_finished(const ltsg_governor* governor); /* 1: no more updates needed */

/* The saturated DTLQ control for the shift in force at step `step`, km/s^2 (the controller
 * the governor's predictions assume); also writes the virtual target when `target` is not NULL. */
ltsg_status ltsg_governor_control(const ltsg_governor* governor,
                                  int64_t step,
                                  const double deputy_eci[6],
                                  double u_km_s2[3],
                                  double target_eci[6]);
/* The Chief's ECI state at step `step`, from the governor's ephemeris table. */
ltsg_status ltsg_governor_chief(const ltsg_governor* governor, int64_t step, double chief_eci[6]);
/* The governor's own plant model: the Deputy one control period on under u held (two-body,
 * RK4). For simulations and replays; a flight plant is the vehicle. */
ltsg_status ltsg_governor_propagate(const ltsg_governor* governor,
                                    const double deputy_eci[6],
                                    const double u_km_s2[3],
                                    double next_eci[6]);

const char* ltsg_status_string(ltsg_status status);

#ifdef __cplusplus
}
#endif

#endif /* LTSG_GOVERNOR_C_H */

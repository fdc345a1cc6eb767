/* SPDX-License-Identifier: MIT */
/* A cFS-style application (docs/flight.md, "Integrating it"): the governor file is loaded at
 * init (the only allocation), every navigation message is answered with the DTLQ command for
 * the shift in force, and every P_TSG the governor updates. An update that finds no verified
 * shift keeps the shift in force and says so (LTSG_FLAG_UNVERIFIED): the fault manager decides
 * what that means for the mission (abort, hold, continue); the governor never hides one.
 * Built with the desktop shim (cfe_shim.h) it flies the file's reference mission in a loop of
 * its own: ltsg_gov_app GOV.bin */
#include "ltsg_gov_app.h"

#include <stdio.h>
#include <string.h>

#include "cfe_shim.h"
#include "ltsg/governor_c.h"

enum {
  LTSG_GOV_INIT_EID = 1,
  LTSG_GOV_LOAD_ERR_EID,
  LTSG_GOV_INFEASIBLE_EID,
  LTSG_GOV_UNVERIFIED_EID,
  LTSG_GOV_DONE_EID
};

typedef struct {
  ltsg_governor* gov;
  ltsg_info info;
  int initialized;
  uint32_t unverified;
} LTSG_GOV_AppData_t;

static LTSG_GOV_AppData_t g_app;

static CFE_Status_t LTSG_GOV_Init(const char* table_path) {
  char message[256];
  memset(&g_app, 0, sizeof g_app);
  ltsg_status s = ltsg_governor_create(table_path, &g_app.gov, message, sizeof message);
  if (s != LTSG_OK) {
    CFE_EVS_SendEvent(LTSG_GOV_LOAD_ERR_EID, CFE_EVS_EventType_ERROR, "governor file: %s (%s)",
                      message, ltsg_status_string(s));
    return -1;
  }
  ltsg_governor_info(g_app.gov, &g_app.info);
  CFE_EVS_SendEvent(LTSG_GOV_INIT_EID, CFE_EVS_EventType_INFORMATION,
                    "%s governor loaded, CRC-32 %08x, update every %lld steps",
                    g_app.info.kind ? "L-TSG" : "TSG", (unsigned)g_app.info.crc32,
                    (long long)g_app.info.update_every_steps);
  return CFE_SUCCESS;
}

/* One navigation message in, one command message out. */
static void LTSG_GOV_ProcessNav(const LTSG_GOV_NavMsg_t* nav) {
  LTSG_GOV_ShiftMsg_t out;
  memset(&out, 0, sizeof out);
  out.step = nav->step;
  if (!g_app.initialized) {
    ltsg_initial init;
    ltsg_governor_initialize(g_app.gov, nav->step, nav->deputy_eci, &init);
    if (!init.feasible) {
      CFE_EVS_SendEvent(LTSG_GOV_INFEASIBLE_EID, CFE_EVS_EventType_ERROR,
                        "no feasible shift at step %lld: %s", (long long)nav->step, init.message);
      return;
    }
    g_app.initialized = 1;
  } else if (nav->step % g_app.info.update_every_steps == 0 && !ltsg_governor_finished(g_app.gov)) {
    ltsg_update u;
    ltsg_governor_update(g_app.gov, nav->step, nav->deputy_eci, &u);
    out.flags = u.flags;
    out.termination = u.termination;
    out.learned = u.learned;
    if (u.flags & LTSG_FLAG_UNVERIFIED) {
      ++g_app.unverified;
      CFE_EVS_SendEvent(LTSG_GOV_UNVERIFIED_EID, CFE_EVS_EventType_ERROR,
                        "step %lld: no verified shift, %.6f s kept", (long long)nav->step,
                        u.t_back_s);
    }
  }
  out.t_back_s = ltsg_governor_shift(g_app.gov);
  ltsg_governor_control(g_app.gov, nav->step, nav->deputy_eci, out.u_km_s2, NULL);
  CFE_SB_TransmitShift(&out);
}

/* The app's main: init, then the run loop on the software bus (CFE_ES_RunLoop in cFS). */
static int LTSG_GOV_AppMain(const char* table_path) {
  if (LTSG_GOV_Init(table_path) != CFE_SUCCESS) return 1;
  LTSG_GOV_NavMsg_t nav;
  int got;
  while ((got = CFE_SB_ReceiveNav(&nav, 1000)) >= 0)
    if (got == 1) LTSG_GOV_ProcessNav(&nav);
  CFE_EVS_SendEvent(LTSG_GOV_DONE_EID, CFE_EVS_EventType_INFORMATION,
                    "done: t_back = %.6f s, %u unverified updates", ltsg_governor_shift(g_app.gov),
                    (unsigned)g_app.unverified);
  const int docked = ltsg_governor_shift(g_app.gov) == 0.0;
  ltsg_governor_destroy(g_app.gov);
  return g_app.unverified == 0 && docked ? 0 : 1;
}

/* --- desktop shim: the vehicle is the governor's own plant model ---------------------------- */

static double g_x[6];
static int64_t g_k;
static double g_last_u[3];

int CFE_SB_ReceiveNav(void* msg, int timeout_ms) {
  (void)timeout_ms;
  if (g_k >= g_app.info.total_steps) return -1;
  LTSG_GOV_NavMsg_t* nav = (LTSG_GOV_NavMsg_t*)msg;
  nav->step = g_k;
  memcpy(nav->deputy_eci, g_x, sizeof g_x);
  return 1;
}

void CFE_SB_TransmitShift(const void* msg) {
  const LTSG_GOV_ShiftMsg_t* s = (const LTSG_GOV_ShiftMsg_t*)msg;
  double next[6];
  memcpy(g_last_u, s->u_km_s2, sizeof g_last_u);
  ltsg_governor_propagate(g_app.gov, g_x, g_last_u, next);
  memcpy(g_x, next, sizeof g_x);
  ++g_k;
}

int main(int argc, char** argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: %s GOV.bin\n", argv[0]);
    return 2;
  }
  /* The reference start comes from the file; a vehicle's comes from navigation. */
  ltsg_governor* probe = NULL;
  char message[256];
  if (ltsg_governor_create(argv[1], &probe, message, sizeof message) != LTSG_OK) {
    fprintf(stderr, "%s\n", message);
    return 2;
  }
  ltsg_info info;
  ltsg_governor_info(probe, &info);
  memcpy(g_x, info.deputy0, sizeof g_x);
  ltsg_governor_destroy(probe);
  return LTSG_GOV_AppMain(argv[1]);
}

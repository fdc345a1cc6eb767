/* SPDX-License-Identifier: MIT */
/* The few cFE services ltsg_gov_app.c uses, as a desktop shim so the skeleton builds and runs
 * anywhere (tests/CMakeLists.txt). In a cFS mission, include "cfe.h" instead and delete this
 * file: the calls below keep cFE's names and meanings, simplified (one pipe, no headers). */
#ifndef LTSG_CFE_SHIM_H
#define LTSG_CFE_SHIM_H

#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>

#define CFE_SUCCESS 0
#define CFE_EVS_EventType_INFORMATION 2
#define CFE_EVS_EventType_ERROR 4
typedef int32_t CFE_Status_t;

/* Events: a line on stderr. */
static CFE_Status_t CFE_EVS_SendEvent(uint16_t id, uint16_t type, const char* spec, ...) {
  va_list args;
  va_start(args, spec);
  fprintf(stderr, "EVS %u/%u: ", (unsigned)id, (unsigned)type);
  vfprintf(stderr, spec, args);
  fputc('\n', stderr);
  va_end(args);
  return CFE_SUCCESS;
}

/* The software bus, reduced to two functions the shim's main() provides. */
int CFE_SB_ReceiveNav(void* msg, int timeout_ms); /* 1: a message, 0: none, -1: end */
void CFE_SB_TransmitShift(const void* msg);

#endif

/* SPDX-License-Identifier: MIT */
/* A qemu-user TCG plugin (plugin API version 1, qemu 7.2) that counts the guest instructions
 * executed between marker system calls 23130(1) and 23130(2) and writes one count per bracket,
 * in order, to the file named by its `out=` argument. Guest instructions, not host ones: the
 * same count on any machine, for aarch64, armhf or x86-64 guests.
 *   qemu-aarch64 -plugin ./libqemu_insn_plugin.so,out=counts.txt ./count_update gov.bin
 * The few declarations below are the plugin ABI of qemu's include/qemu/qemu-plugin.h. */
#include <inttypes.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef uint64_t qemu_plugin_id_t;
typedef struct qemu_info_t qemu_info_t;
struct qemu_plugin_tb;
enum qemu_plugin_op { QEMU_PLUGIN_INLINE_ADD_U64 };
typedef void (*tb_trans_cb)(qemu_plugin_id_t, struct qemu_plugin_tb*);
typedef void (*syscall_cb)(qemu_plugin_id_t,
                           unsigned int,
                           int64_t,
                           uint64_t,
                           uint64_t,
                           uint64_t,
                           uint64_t,
                           uint64_t,
                           uint64_t,
                           uint64_t,
                           uint64_t);
typedef void (*udata_cb)(qemu_plugin_id_t, void*);
void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t id, tb_trans_cb cb);
void qemu_plugin_register_vcpu_tb_exec_inline(struct qemu_plugin_tb* tb,
                                              enum qemu_plugin_op op,
                                              void* ptr,
                                              uint64_t imm);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb* tb);
void qemu_plugin_register_vcpu_syscall_cb(qemu_plugin_id_t id, syscall_cb cb);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t id, udata_cb cb, void* userdata);

__attribute__((visibility("default"))) int qemu_plugin_version = 1;

static uint64_t g_insns; /* guest instructions executed so far (single-threaded guest) */
static uint64_t g_start;
static uint64_t* g_counts;
static size_t g_n, g_cap;
static char g_out[4096] = "insn_counts.txt";

static void on_tb(qemu_plugin_id_t id, struct qemu_plugin_tb* tb) {
  (void)id;
  qemu_plugin_register_vcpu_tb_exec_inline(tb, QEMU_PLUGIN_INLINE_ADD_U64, &g_insns,
                                           qemu_plugin_tb_n_insns(tb));
}

static void on_syscall(qemu_plugin_id_t id,
                       unsigned int vcpu,
                       int64_t num,
                       uint64_t a1,
                       uint64_t a2,
                       uint64_t a3,
                       uint64_t a4,
                       uint64_t a5,
                       uint64_t a6,
                       uint64_t a7,
                       uint64_t a8) {
  (void)id, (void)vcpu, (void)a2, (void)a3, (void)a4, (void)a5, (void)a6, (void)a7, (void)a8;
  if (num != 23130) return;
  if (a1 == 1) {
    g_start = g_insns;
  } else if (a1 == 2) {
    if (g_n == g_cap) {
      g_cap = g_cap ? 2 * g_cap : 4096;
      g_counts = realloc(g_counts, g_cap * sizeof *g_counts);
      if (g_counts == NULL) abort();
    }
    g_counts[g_n++] = g_insns - g_start;
  }
}

static void at_exit(qemu_plugin_id_t id, void* p) {
  (void)id, (void)p;
  FILE* f = fopen(g_out, "w");
  if (f == NULL) return;
  for (size_t i = 0; i < g_n; ++i) fprintf(f, "%" PRIu64 "\n", g_counts[i]);
  fprintf(f, "# total %" PRIu64 "\n", g_insns);
  fclose(f);
}

__attribute__((visibility("default"))) int qemu_plugin_install(qemu_plugin_id_t id,
                                                               const qemu_info_t* info,
                                                               int argc,
                                                               char** argv) {
  (void)info;
  for (int i = 0; i < argc; ++i)
    if (strncmp(argv[i], "out=", 4) == 0) snprintf(g_out, sizeof g_out, "%s", argv[i] + 4);
  qemu_plugin_register_vcpu_tb_trans_cb(id, on_tb);
  qemu_plugin_register_vcpu_syscall_cb(id, on_syscall);
  qemu_plugin_register_atexit_cb(id, at_exit, NULL);
  return 0;
}

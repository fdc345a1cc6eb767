// SPDX-License-Identifier: MIT
// A full disk for one file, by LD_PRELOAD (tests/apps/full_disk_test.cpp): writes to files whose
// path contains $LTSG_ENOSPC_MATCH succeed for $LTSG_ENOSPC_AFTER_BYTES bytes in all (0 when
// unset), then fail with ENOSPC, as the kernel does when a file system fills. Every other write
// goes through untouched, so one writer of a command can be failed at a time.
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

static long long g_written = 0;  // bytes written to matching files so far

// How many of `n` bytes a write to `fd` may write: n for other files, less once the budget of
// the matching files is spent (0: the write fails with ENOSPC).
static size_t Allowed(int fd, size_t n) {
  const char* match = getenv("LTSG_ENOSPC_MATCH");
  if (match == NULL || *match == '\0') return n;
  char link[64], path[4096];
  snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t len = readlink(link, path, sizeof path - 1);
  if (len <= 0) return n;
  path[len] = '\0';
  if (strstr(path, match) == NULL) return n;
  const char* after = getenv("LTSG_ENOSPC_AFTER_BYTES");
  const long long budget = after != NULL ? atoll(after) : 0;
  const long long left = budget - g_written;
  if (left <= 0) return 0;
  const size_t allowed = (size_t)left < n ? (size_t)left : n;
  g_written += (long long)allowed;
  return allowed;
}

ssize_t write(int fd, const void* buf, size_t n) {
  static ssize_t (*real)(int, const void*, size_t) = NULL;
  if (real == NULL) real = (ssize_t(*)(int, const void*, size_t))dlsym(RTLD_NEXT, "write");
  const size_t k = Allowed(fd, n);
  if (n > 0 && k == 0) {
    errno = ENOSPC;
    return -1;
  }
  return real(fd, buf, k);
}

ssize_t pwrite(int fd, const void* buf, size_t n, off_t at) {
  static ssize_t (*real)(int, const void*, size_t, off_t) = NULL;
  if (real == NULL) real = (ssize_t(*)(int, const void*, size_t, off_t))dlsym(RTLD_NEXT, "pwrite");
  const size_t k = Allowed(fd, n);
  if (n > 0 && k == 0) {
    errno = ENOSPC;
    return -1;
  }
  return real(fd, buf, k, at);
}

ssize_t pwrite64(int fd, const void* buf, size_t n, off_t at) { return pwrite(fd, buf, n, at); }

ssize_t writev(int fd, const struct iovec* iov, int count) {
  static ssize_t (*real)(int, const struct iovec*, int) = NULL;
  if (real == NULL) real = (ssize_t(*)(int, const struct iovec*, int))dlsym(RTLD_NEXT, "writev");
  size_t n = 0;
  for (int i = 0; i < count; ++i) n += iov[i].iov_len;
  if (n > 0 && Allowed(fd, n) < n) {  // all or nothing: simpler than a partial vector
    errno = ENOSPC;
    return -1;
  }
  return real(fd, iov, count);
}

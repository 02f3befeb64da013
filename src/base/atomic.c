/* Atomic files: written to a temporary file next to the target and renamed over it only when
 * everything was written, so that a failure or a kill never leaves a half-written output. */
#define _POSIX_C_SOURCE 200809L
#include "base/base.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* The process's umask, read once: umask() can only be read by setting it, and the set-and-restore
 * raced between threads (files written at once by the scan's threads came out 0666 whatever the
 * umask: found by review). */
static mode_t the_umask;
static pthread_once_t umask_once = PTHREAD_ONCE_INIT;
static void read_umask(void)
{
  the_umask = umask(0);
  umask(the_umask);
}
mode_t cf_umask(void)
{
  pthread_once(&umask_once, read_umask);
  return the_umask;
}

cf_status cf_write_atomic(const char *path, const char *data, size_t len)
{
  char *tmp;
  FILE *f = cf_atomic_open(path, &tmp);
  if (!f) return CF_EIO;
  return cf_atomic_commit(f, tmp, path, fwrite(data, 1, len, f) == len);
}

FILE *cf_atomic_open(const char *path, char **tmpname)
{
  size_t pl = strlen(path);
  char *tmp = malloc(pl + 16);
  if (!tmp) return NULL;
  snprintf(tmp, pl + 16, "%s.tmpXXXXXX", path);
  int fd = mkstemp(tmp);
  if (fd < 0) {
    free(tmp);
    return NULL;
  }
  fchmod(fd, 0666 & ~cf_umask());
  FILE *f = fdopen(fd, "wb");
  if (!f) {
    close(fd);
    unlink(tmp);
    free(tmp);
    return NULL;
  }
  *tmpname = tmp;
  return f;
}

static cf_status commit(FILE *f, char *tmpname, const char *path, int ok, int sync)
{
  ok = ok && !ferror(f) && fflush(f) == 0 && (!sync || fsync(fileno(f)) == 0);
  ok = (fclose(f) == 0) && ok;
  if (ok) ok = rename(tmpname, path) == 0;
  if (!ok) unlink(tmpname);
  free(tmpname);
  return ok ? CF_OK : CF_EIO;
}

cf_status cf_atomic_commit(FILE *f, char *tmpname, const char *path, int ok)
{
  return commit(f, tmpname, path, ok, 1);
}

cf_status cf_atomic_commit_unsynced(FILE *f, char *tmpname, const char *path, int ok)
{
  return commit(f, tmpname, path, ok, 0);
}

/* Without the fsync (64 fsyncs cost a 10^6-point scan 0.2-0.3 s, more than writing the chunks):
 * for files whose reader checks them whole, as scan chunks are (size, identity, CRC-32).  The
 * rename is still atomic for a killed process; after a power loss such a file may be found
 * damaged, never taken as good. */
cf_status cf_write_atomic_unsynced(const char *path, const char *data, size_t len)
{
  char *tmp;
  FILE *f = cf_atomic_open(path, &tmp);
  if (!f) return CF_EIO;
  return commit(f, tmp, path, fwrite(data, 1, len, f) == len, 0);
}

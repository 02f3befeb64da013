/* Strings reach gnuplot as data: every string quoted by cf_gpq_str, printed back by gnuplot itself
 * (set print to a file), is the string, byte for byte, and no injection runs (a marker file is never
 * made).  Names with quotes, doubled quotes, backquotes, @, newlines, digits after escapes, UTF-8. */
#define _POSIX_C_SOURCE 200809L
#include "check.h"
#include "io/io.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int main(void)
{
  const char *cases[] = {"plain/name_1.png", "a''b", "'x", "''''", "x'''y", "s';system('touch MARK');print '",
                         "b`touch MARK`q", "d\"; system(\"touch MARK\"); print \"", "@x", "a\nsystem(\"touch MARK\")",
                         "t = 1 (x0401)", "\xc3\xa9t\xc3\xa9 \\ back\\slash", "=0123456789", ""};
  char dir[] = "/tmp/cf-test-gnuplot-XXXXXX";
  if (!mkdtemp(dir)) return 1;
  char out[256], mark[256];
  snprintf(out, sizeof out, "%s/printed", dir);
  snprintf(mark, sizeof mark, "%s/MARK", dir);
  if (chdir(dir) != 0) return 1;
  size_t n = sizeof cases / sizeof cases[0];
  cf_gpq q = {0};
  char script[16384];
  int w = snprintf(script, sizeof script, "set print %s\n", cf_gpq_str(&q, out));
  for (size_t i = 0; i < n; i++) w += snprintf(script + w, sizeof script - (size_t)w, "print %s\n", cf_gpq_str(&q, cases[i]));
  check_true(!q.bad, "every case is quoted");
  cf_gpq_free(&q);
  check_int(cf_gnuplot(script), CF_OK, "gnuplot reads the script");
  FILE *f = fopen(out, "r");
  check_true(f != NULL, "gnuplot printed the strings back");
  char line[1024];
  for (size_t i = 0; f && i < n; i++) {
    /* a newline inside a case prints as two lines: read as many */
    char got[2048] = "";
    size_t lines = 1;
    for (const char *c = cases[i]; *c; c++) lines += *c == '\n';
    for (size_t l = 0; l < lines && fgets(line, sizeof line, f); l++) strncat(got, line, sizeof got - strlen(got) - 1);
    size_t gl = strlen(got);
    if (gl && got[gl - 1] == '\n') got[gl - 1] = 0;
    char what[160];
    snprintf(what, sizeof what, "case %zu comes back byte for byte", i);
    check_true(strcmp(got, cases[i]) == 0, what);
  }
  if (f) fclose(f);
  check_true(access(mark, F_OK) != 0, "no injected command ran");
  /* longer than 1 kB quoted: refused, never cut */
  char big[2000];
  memset(big, '\'', sizeof big - 1);
  big[sizeof big - 1] = 0;
  cf_gpq b = {0};
  check_true(strcmp(cf_gpq_str(&b, big), "\"\"") == 0 && b.bad, "a name longer than 1 kB quoted is refused");
  cf_gpq_free(&b);
  unlink(out);
  if (chdir("/") == 0) rmdir(dir);
  return check_summary();
}

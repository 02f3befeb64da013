/* libFuzzer target: the command line.  The input is split at newlines into at most 64
 * arguments after "curvefold", and the CLI's argument reader runs on them (every command's
 * options, --set and --set-file, the caps): no crash, hang or leak.  No problem file is read and
 * nothing is written (cf_cli_parse stops after the arguments).  Inputs naming /dev, /proc or /sys
 * are skipped: --set-file /dev/stdin would wait for input, which is the terminal's behaviour, not a
 * bug.  Run with -close_fd_mask=3 (make fuzz): the usage texts of a million runs are not the point. */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int cf_cli_parse(int argc, char **argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  if (size > 4096) return 0;
  char *text = malloc(size + 1);
  if (!text) return 0;
  memcpy(text, data, size);
  text[size] = 0;
  if (strstr(text, "/dev") || strstr(text, "/proc") || strstr(text, "/sys")) {
    free(text);
    return 0;
  }
  char *argv[66];
  int argc = 0;
  argv[argc++] = "curvefold";
  for (char *p = text; argc < 65;) {
    argv[argc++] = p;
    char *nl = memchr(p, '\n', (size_t)(text + size - p));
    if (!nl) break;
    *nl = 0;
    p = nl + 1;
  }
  argv[argc] = NULL;
  cf_cli_parse(argc, argv);
  free(text);
  return 0;
}

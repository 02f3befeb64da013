#!/bin/sh
# Runs a test program, under valgrind when CF_VALGRIND is set (make check-valgrind): any
# memory error or definite/indirect leak fails the test.
if [ -n "${CF_VALGRIND:-}" ]; then
  exec valgrind -q --error-exitcode=99 --leak-check=full --show-possibly-lost=no --errors-for-leak-kinds=definite,indirect \
    --suppressions="$(dirname "$0")/valgrind.supp" "$@"
fi
exec "$@"

#!/bin/sh
# expect-exit.sh CODE CMD [ARG...]: runs CMD and succeeds only if it exits with exactly CODE.
# lit substitution %expect-exit. Unlike `not`, it tells exit 2 (invalid data) from exit 3 (i/o
# error) and from a crash. CMD's stdin, stdout and stderr pass through unchanged.
if [ $# -lt 2 ]; then
  echo "usage: expect-exit.sh CODE CMD [ARG...]" >&2
  exit 125
fi
expected=$1
shift
case $expected in
  ''|*[!0-9]*) echo "expect-exit.sh: error: CODE must be a number, got '$expected'" >&2; exit 125 ;;
esac
"$@"
actual=$?
if [ "$actual" -ne "$expected" ]; then
  echo "expect-exit.sh: error: '$*' exited with $actual, expected $expected" >&2
  exit 1
fi
exit 0

#!/bin/bash
# For each bad input in $1: task-check and cspace-build must agree on the exit code and message.
dir=$1; tmp=$2; n=0
for f in "$dir"/*.txtpb; do
  case $(basename "$f") in valid-*|clockwise*|collinear-vertex*|contact-goal*) continue ;; esac
  task-check "$f" > "$tmp/tc.out" 2> "$tmp/tc.err"; tc=$?
  [ "$tc" = 0 ] && continue
  cspace-build "$f" -o "$tmp/out.pb" > "$tmp/cb.out" 2> "$tmp/cb.err"; cb=$?
  n=$((n + 1))
  sed 's/^task-check: /TOOL: /' "$tmp/tc.err" > "$tmp/tc.norm"
  sed 's/^cspace-build: /TOOL: /' "$tmp/cb.err" > "$tmp/cb.norm"
  if [ "$tc" != "$cb" ] || ! cmp -s "$tmp/tc.norm" "$tmp/cb.norm" || [ -s "$tmp/cb.out" ] || \
     ls "$tmp" | grep -q '^out.pb'; then
    echo "MISMATCH $(basename "$f"): task-check $tc, cspace-build $cb"
    cat "$tmp/tc.err" "$tmp/cb.err"
  fi
  rm -f "$tmp"/out.pb*
done
echo "checked $n bad inputs"

#!/usr/bin/env bash
# Checks that clang-format (.clang-format: Google style, 120 columns) leaves every C++ file of the
# repository unchanged; lists the files it would change and exits 1 if there are any.
#
#   scripts/format-check.sh            every tracked *.cc and *.h
#   scripts/format-check.sh FILE...    only these files
#
# `make format` rewrites the files in place.
set -euo pipefail
cd "$(dirname "$0")/.."
CLANG_FORMAT=${CLANG_FORMAT:-clang-format}
if ! command -v "$CLANG_FORMAT" > /dev/null; then
  echo "format-check: error: $CLANG_FORMAT not found (Debian package clang-format)" >&2
  exit 3
fi
if [ $# -gt 0 ]; then files=("$@"); else mapfile -t files < <(git ls-files '*.cc' '*.h'); fi
changed=0
for f in "${files[@]}"; do
  if ! "$CLANG_FORMAT" --style=file "$f" | cmp -s - "$f"; then
    echo "$f"
    changed=$((changed + 1))
  fi
done
if [ "$changed" -gt 0 ]; then
  echo "format-check: $changed of ${#files[@]} files would be changed by clang-format (make format)" >&2
  exit 1
fi
echo "format-check: ${#files[@]} files formatted"

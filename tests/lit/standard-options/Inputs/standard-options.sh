#!/bin/bash
# standard-options.sh TMP KIND TOOL ARG...: runs TOOL with the standard options of common/cli.h
# and prints, for each case, its exit code, stdout and stderr, for FileCheck against
# standard-options.check (the same for every tool) and the tool's own test file.
#
# KIND is the kind of artefact the tool reads, task or cspace. ARG... are the arguments of a run
# that reads one, with the placeholder @INPUT@ where it goes, e.g. `task-check @INPUT@`,
# `fmp-pb dump --kind task @INPUT@`, `cspace-build @INPUT@ -o TMP/out.pb` (KIND task) or
# `cspace-query sample @INPUT@` (KIND cspace). TMP is a scratch directory (emptied first).
set -u
if [ $# -lt 4 ]; then
  echo "usage: standard-options.sh TMP KIND TOOL ARG..." >&2
  exit 125
fi
tmp=$1
kind=$2
tool=$3
shift 3
template=("$@")
here=$(cd "$(dirname "$0")" && pwd)

rm -rf "$tmp"
mkdir -p "$tmp"
sample="$here/../../../../samples/peg-in-hole/task.txtpb"
case $kind in
  task)
    # A valid input, for --list-inputs.
    cp "$sample" "$tmp/input"
    # An artefact of another kind, given where a task is expected.
    echo 'header { magic: "fmp" kind: ARTEFACT_KIND_CSPACE schema_version: 1 }' > "$tmp/wrong-kind"
    # A task from a future schema version: the header says so, the rest is the sample.
    { echo 'header { magic: "fmp" kind: ARTEFACT_KIND_TASK schema_version: 99 }'; cat "$sample"; } \
      > "$tmp/future-version"
    ;;
  cspace)
    # --list-inputs does not read its inputs.
    echo 'header { magic: "fmp" kind: ARTEFACT_KIND_CSPACE schema_version: 1 }' > "$tmp/input"
    # A task (converted, so with a header) where a cspace is expected.
    { echo 'header { magic: "fmp" kind: ARTEFACT_KIND_TASK schema_version: 1 }'; cat "$sample"; } \
      > "$tmp/wrong-kind"
    echo 'header { magic: "fmp" kind: ARTEFACT_KIND_CSPACE schema_version: 99 }' > "$tmp/future-version"
    ;;
  *)
    echo "standard-options.sh: error: unknown KIND '$kind' (task or cspace)" >&2
    exit 125
    ;;
esac

# run NAME INPUT [EXTRA...]: runs the template with @INPUT@ replaced by INPUT (dropped when INPUT
# is empty), then EXTRA, and prints what happened.
run() {
  local name=$1 input=$2
  shift 2
  local args=() a
  for a in "${template[@]}"; do
    if [ "$a" = "@INPUT@" ]; then
      [ -n "$input" ] && args+=("$input")
    else
      args+=("$a")
    fi
  done
  show "$name" "$tool" "${args[@]}" "$@"
}

# show NAME CMD...: runs CMD (stdin empty) and prints its exit code, stdout and stderr.
show() {
  local name=$1
  shift
  "$@" < /dev/null > "$tmp/stdout" 2> "$tmp/stderr"
  local code=$?
  echo "=== $name"
  echo "exit $code"
  echo "--- stdout"
  cat "$tmp/stdout"
  echo "--- stderr"
  cat "$tmp/stderr"
}

show "--help" "$tool" --help
show "-h" "$tool" -h
show "--version" "$tool" --version
run "unknown option" "$tmp/input" --no-such-option
run "unknown short option" "$tmp/input" -Z
run "value given to a flag" "$tmp/input" --quiet=yes
run "missing argument" ""
run "missing input file" "$tmp/no-such-file"
run "--list-inputs" "$tmp/input" --list-inputs
run "wrong kind" "$tmp/wrong-kind"
run "unknown schema version" "$tmp/future-version"
echo "=== end"

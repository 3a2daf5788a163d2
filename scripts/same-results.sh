#!/usr/bin/env bash
# Runs every diagram in diagrams/ with two rigflow binaries and compares the result files byte
# for byte: a change that should not move a number (unit checks, a refactor) must leave every
# run's CSV identical. Usage: scripts/same-results.sh OLD_RIGFLOW NEW_RIGFLOW
# Prints one line per diagram (same / DIFFERENT / refused by one) and exits 1 on any difference.
set -uo pipefail
old=$1 new=$2
cd "$(dirname "$0")/.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
for diagram in diagrams/*.yaml; do
  name=$(basename "$diagram" .yaml)
  "$old" run "$diagram" --out "$work/$name.old.csv" > /dev/null 2> "$work/$name.old.err"
  old_exit=$?
  "$new" run "$diagram" --out "$work/$name.new.csv" > /dev/null 2> "$work/$name.new.err"
  new_exit=$?
  if [ "$old_exit" -ne 0 ] || [ "$new_exit" -ne 0 ]; then
    echo "$name: exit $old_exit (old) and $new_exit (new)"; cat "$work/$name.new.err"
    [ "$old_exit" -eq "$new_exit" ] || status=1
  elif cmp -s "$work/$name.old.csv" "$work/$name.new.csv"; then
    echo "$name: same ($(wc -l < "$work/$name.new.csv") lines)"
  else
    echo "$name: DIFFERENT"; status=1
  fi
done
exit $status

#!/usr/bin/env bash
# `make run`'s experiment with crafter's LF env written as a declaration (declared_grid running
# src/domains/crafter/declared/lf_dynamics.yaml) must give the same summary.json, byte for byte,
# as with the hand-written crafter_grid: the same draws make the same curricula (docs/lf_dynamics.md,
# "Crafter as a declaration"). `make check-declared` runs it.
#
# Usage: scripts/check-declared-run.sh LFGEN RUN_OUT DECLARED_OUT JOBS
#   LFGEN: the CLI; RUN_OUT: make run's folder (run here when it holds no summary.json, resumed
#   when cut off); DECLARED_OUT: the declared run's folder (its spec and config are written to
#   DECLARED_OUT/inputs/). Exit status 0 when the two summary.json are identical, 1 when not.
set -euo pipefail
[ $# -eq 4 ] || { echo "usage: $0 LFGEN RUN_OUT DECLARED_OUT JOBS" >&2; exit 2; }
lfgen=$(realpath "$1")
run_out=$2
declared_out=$3
jobs=$4
src=$(realpath "$(dirname "$0")/..")

if [ ! -f "$run_out/summary.json" ]; then
  "$lfgen" experiment "$src/configs/crafter.yaml" --out "$run_out" --jobs "$jobs"
fi

# The spec and the config as make run's, but for the LF env and the paths they name.
inputs="$declared_out/inputs"
mkdir -p "$inputs"
spec="$(realpath "$inputs")/crafter.yaml"
sed -e "s#^envs: {hf: crafter_turtlebot, lf: crafter_grid}\$#envs: {hf: crafter_turtlebot, lf: declared_grid}\nlf_dynamics: $src/src/domains/crafter/declared/lf_dynamics.yaml#" \
  "$src/src/domains/crafter/crafter.yaml" > "$spec.tmp"
grep -q "^lf_dynamics: " "$spec.tmp" || {
  echo "$0: crafter.yaml has no line 'envs: {hf: crafter_turtlebot, lf: crafter_grid}' to replace; update this script" >&2
  exit 2
}
mv "$spec.tmp" "$spec"
sed -e "s#^spec: .*#spec: $spec#" \
  -e "s#^handcrafted: ../#handcrafted: $src/#" "$src/configs/crafter.yaml" > "$inputs/experiment.yaml"
"$lfgen" experiment "$inputs/experiment.yaml" --out "$declared_out" --jobs "$jobs"

if cmp "$run_out/summary.json" "$declared_out/summary.json"; then
  echo "declared crafter LF: summary.json identical to make run's ($run_out/summary.json)"
else
  echo "declared crafter LF: summary.json differs from make run's:" >&2
  diff "$run_out/summary.json" "$declared_out/summary.json" | head -40 >&2 || true
  exit 1
fi

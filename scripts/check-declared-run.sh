#!/usr/bin/env bash
# An experiment with crafter's LF env written as a declaration (declared_grid running
# src/domains/crafter/declared/lf_dynamics.yaml) must give the same summary.json, byte for byte,
# as with the hand-written crafter_grid: the same draws make the same curricula
# (docs/lf_dynamics.md, "Crafter as a declaration"). `make check-declared` runs it on make run's
# config; the pipeline test declared_domain on configs/crafter_smoke.yaml.
#
# Usage: scripts/check-declared-run.sh LFGEN CONFIG RUN_OUT DECLARED_OUT JOBS
#   LFGEN: the CLI; CONFIG: an experiment config on src/domains/crafter/crafter.yaml; RUN_OUT:
#   its folder on the hand-written env (run here when it holds no summary.json, resumed when cut
#   off); DECLARED_OUT: the declared run's folder (its spec and config are written to
#   DECLARED_OUT/inputs/). Exit status 0 when the two summary.json are identical, 1 when not, 2
#   on bad arguments.
set -euo pipefail
[ $# -eq 5 ] || { echo "usage: $0 LFGEN CONFIG RUN_OUT DECLARED_OUT JOBS" >&2; exit 2; }
lfgen=$(realpath "$1")
config=$(realpath "$2")
run_out=$3
declared_out=$4
jobs=$5
src=$(realpath "$(dirname "$0")/..")
config_dir=$(dirname "$config")
grep -q "^spec: .*src/domains/crafter/crafter.yaml\$" "$config" || {
  echo "$0: $config is not an experiment on src/domains/crafter/crafter.yaml (its spec: line)" >&2
  exit 2
}

if [ ! -f "$run_out/summary.json" ]; then
  "$lfgen" experiment "$config" --out "$run_out" --jobs "$jobs"
fi

# The spec and the config as CONFIG's, but for the LF env and the paths they name.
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
# The config's other relative paths (lines `handcrafted: FILE` and `agent: FILE`) are read from
# its own folder.
sed -e "s#^spec: .*#spec: $spec#" \
  -e "s#^handcrafted: \([^/].*\)#handcrafted: $config_dir/\1#" \
  -e "s#^\([[:space:]]*agent: \)\([^/{].*\)#\1$config_dir/\2#" "$config" > "$inputs/experiment.yaml"
"$lfgen" experiment "$inputs/experiment.yaml" --out "$declared_out" --jobs "$jobs"

if cmp "$run_out/summary.json" "$declared_out/summary.json"; then
  echo "declared crafter LF: summary.json identical to the hand-written env's ($run_out/summary.json)"
else
  echo "declared crafter LF: summary.json differs from the hand-written env's:" >&2
  diff "$run_out/summary.json" "$declared_out/summary.json" | head -40 >&2 || true
  exit 1
fi

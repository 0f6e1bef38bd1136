#!/usr/bin/env bash
# Copies an experiment folder (`lfgen experiment --out OUT`) to DEST without what only a run in
# flight needs: every checkpoint.bin (a run's agent, with HER's replay: tens of MB a run), the
# lock files, temporary files, and the HF runs that have not finished (no result.json).
#
# `lfgen experiment CONFIG --out DEST` reads the copy back: the LF searches and the finished HF
# runs as they were (none is trained again: the experiment needs their results, not their
# agents), the other runs from their start, and, once every run is there, the same summary.json
# as the original folder's. So the copy is what to keep of a long experiment, or to carry to
# another machine and finish there.
#
# Usage: tools/archive_experiment.sh OUT DEST     (DEST: a new or empty folder)
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: $0 OUT DEST (OUT: an lfgen experiment folder; DEST: a new or empty folder)" >&2
  exit 2
fi
src=$1 dest=$2
if [ ! -f "$src/config.json" ] || [ ! -f "$src/inputs.json" ]; then
  echo "archive_experiment: '$src' is not an experiment folder (it has no config.json and" \
    "inputs.json): give the folder that lfgen experiment --out wrote" >&2
  exit 2
fi
if [ -e "$dest" ] && [ -n "$(ls -A "$dest")" ]; then
  echo "archive_experiment: '$dest' is not empty: choose a new folder" >&2
  exit 2
fi
mkdir -p "$dest"
kept=0 left=0
while IFS= read -r -d '' f; do
  case "$f" in
    ./runs/*/seed_*/*)
      run=$(cut -d/ -f1-4 <<< "$f")  # ./runs/CONDITION/seed_S
      if [ ! -f "$src/$run/result.json" ]; then
        left=$((left + 1))
        continue
      fi
      ;;
  esac
  mkdir -p "$dest/$(dirname "$f")"
  cp -p "$src/$f" "$dest/$f"
  kept=$((kept + 1))
done < <(cd "$src" && find . -type f ! -name checkpoint.bin ! -name lfgen.lock ! -name '*.tmp' \
  -print0 | sort -z)
echo "archive_experiment: $kept files copied to $dest; $left files of unfinished runs left out"

#!/usr/bin/env bash
# Runs each libFuzzer target of BUILD for SECONDS on its seed corpus (fuzz/seeds.txt) and the
# corpus earlier runs grew (BUILD/corpus/TARGET), then prints one line per target: executions,
# seconds, corpus size, findings. A finding (crash, leak, timeout, over-allocation) is written to
# BUILD/findings/TARGET/ and makes the script exit 1.
#   usage: fuzz/run.sh BUILD SECONDS [TARGET...]   (default: every fuzz_* binary in BUILD/fuzz)
set -uo pipefail
cd "$(dirname "$0")/.."
build=$1
seconds=$2
shift 2
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for b in "$build"/fuzz/fuzz_*; do targets+=("$(basename "$b" | sed 's/^fuzz_//')"); done
fi

status=0
summary=()
for t in "${targets[@]}"; do
  bin="$build/fuzz/fuzz_$t"
  [ -x "$bin" ] || { echo "fuzz: no binary $bin" >&2; exit 2; }
  corpus="$build/corpus/$t"
  seeds="$build/seeds/$t"
  findings="$build/findings/$t"
  mkdir -p "$corpus" "$seeds" "$findings"
  # Seeds: the shipped files named in fuzz/seeds.txt, and the kept regression inputs.
  while read -r target pattern; do
    [ "$target" = "$t" ] || continue
    for f in $pattern; do [ -f "$f" ] && cp "$f" "$seeds/"; done
  done < <(grep -v '^#' fuzz/seeds.txt)
  if [ -d "fuzz/regressions/$t" ]; then cp fuzz/regressions/"$t"/* "$seeds/" 2>/dev/null; fi
  log="$build/fuzz-$t.log"
  start=$(date +%s)
  "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
    -max_len=4096 -print_final_stats=1 -artifact_prefix="$findings/" "$corpus" "$seeds" \
    > "$log" 2>&1
  rc=$?
  end=$(date +%s)
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$')
  found=$(find "$findings" -type f | wc -l)
  summary+=("$(printf '%-18s %10s execs %5ss corpus %5s findings %s (rc %s)' "$t" "${execs:-?}" \
    "$((end - start))" "$(find "$corpus" -type f | wc -l)" "$found" "$rc")")
  if [ "$rc" -ne 0 ] || [ "$found" -ne 0 ]; then
    status=1
    echo "fuzz: $t found something; see $log and $findings" >&2
    grep -m5 -E 'ERROR|SUMMARY|panic|deadly|timeout|out-of-memory' "$log" >&2
  fi
done
printf '%s\n' "${summary[@]}"
exit $status

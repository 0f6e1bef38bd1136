#!/usr/bin/env bash
# End-to-end checks of the training pipeline through the CLI, as a user runs it:
#   pipeline_check.sh LFGEN SOURCE_DIR WORK_DIR CHECK
# CHECK is one of:
#   optimize_jobs     lfgen optimize gives the same curriculum.json with 1 and 2 jobs
#   experiment_mpi    a tiny experiment under mpirun -np 2 writes the summary of one process
#   experiment_jobs   a smaller one writes the same summary with 1 and 2 jobs (threads; the
#                     check `make test-tsan` runs under ThreadSanitizer)
#   train_resume      lfgen train killed (SIGKILL) 3, 7 and 5 updates into three runs and run
#                     again ends with the curve and result of an uninterrupted run
#   optimize_resume   lfgen optimize killed 1, 3 and 2 stored nodes into three runs and run
#                     again writes the curriculum.json of an uninterrupted search
#   experiment_resume a tiny experiment killed inside an LF search and inside an HF run (kill
#                     points: LFGEN_KILL_AT, base/kill_point.h) and run again ends with the same
#                     summary; its per-run time-to-threshold is the trainer's; an archive of
#                     it (tools/archive_experiment.sh: no checkpoints) is read back, only its
#                     unfinished run trained again, to the same summary
#   experiment_race   a tiny experiment with lf_raced (experiment/race.h): race.json's winner
#                     and charges are the summary's, its time-to-threshold is the winner's
#                     trainer's plus the charges, and a race killed inside a run ends the same
#   experiment_teacher a tiny experiment with the HF teacher (teacher_lf, teacher_uniform) and
#                     scratch: each teacher run reports its draws and HF steps per task, its
#                     sources' steps within the cap, its time-to-threshold the trainer's; killed
#                     inside an HF run and run again it ends with the same summary
#   experiment_evaluation  a tiny experiment whose LF and HF agents stop on evaluations
#                     (stop.source: evaluation): every task is evaluated, a target stops at its
#                     threshold, and each run's time-to-threshold in summary.json is the
#                     trainer's
#   fidelity_resume   a tiny lfgen fidelity (with transfer pairs) killed inside its runs (twice)
#                     and run again writes the fidelity.json of an uninterrupted one, byte for
#                     byte (fidelity.md too, less its wall-clock line); its steps to threshold
#                     are the trainer's; bad inputs exit 2 with a one-line message
#   fidelity_calibrate a tiny lfgen fidelity --calibrate: each candidate X's LF runs in its own
#                     folder, the HF runs trained once, calibration.json names the best X with its
#                     interval; killed inside a candidate and run again it writes the same files;
#                     lfgen generate --discretization takes the X back; bad values exit 2 before
#                     any work
#   concurrent_writers two lfgen train, two lfgen optimize and two lfgen experiment started
#                     together on one --out: one writes the folder (the files of a run alone),
#                     the other exits 2 naming the folder and the PID that holds it
#   declared_domain   the treasure domain (a spec and no C++; LF env declared_grid): generate,
#                     rollout, render, a tiny optimize and transfer work on it, the same seed
#                     gives the same rollout, and a bad declaration exits 2 naming file and line;
#                     crafter's and pick-place's declarations search the same curriculum and
#                     train the same HER run as the hand-written envs, and
#                     scripts/check-declared-run.sh runs crafter's smoke experiment on both
set -euo pipefail
lfgen=$1 src=$2 work=$3 check=$4
rm -rf "$work" && mkdir -p "$work"
# A low threshold, so that the tiny budgets reach it (the checks compare runs, not learning).
cat > "$work/hf_agent.yaml" <<YAML
stop: {threshold: 0.1, min_episodes: 20}
YAML
cat > "$work/tiny.yaml" <<YAML
spec: $src/src/domains/crafter/crafter.yaml
seeds: 2
conditions: [scratch, lf_curriculum, lf_curriculum_noisy, handcrafted, random]
handcrafted: $src/src/domains/crafter/handcrafted.json
lf:
  beam: {candidates: 2, width: 1, depth: 1}
  source_steps: 30000
  target_steps: 60000
hf:
  source_steps: 60000
  target_steps: 150000
  agent: hf_agent.yaml
  eval: {every: 30000, episodes: 8}
YAML
fail() { echo "FAILED: $*" >&2; exit 1; }
# The experiment's time-to-threshold of every run in SUMMARY is the trainer's steps_to_threshold
# (and at least one run reached it, so that the check checks something).
check_trainer_threshold() {
  /usr/bin/python3 - "$1" <<'PY' || fail "time-to-threshold differs from the trainer's"
import json, sys
runs = json.load(open(sys.argv[1]))["runs"]
n = 0
for cond, per_seed in runs.items():
    for r in per_seed:
        t = r["trainer_steps_to_threshold"]
        if r["censored"]:
            assert t is None, (cond, r)
        else:
            # lf_raced: the winner's trainer counts its own steps, the race's charges come on top
            assert t + r.get("race_overhead_steps", 0) == r["time_to_threshold_with_offset"], (cond, r)
            n += 1
assert n > 0, "no run reached the threshold: the check checked nothing"
PY
}

case "$check" in
  declared_domain)
    spec=$src/src/domains/treasure/treasure.yaml
    "$lfgen" generate "$spec" -o "$work/gen.json" > /dev/null || fail "generate"
    /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); assert d['lf']['target']['objects']['arena']['width'] == 12, d" "$work/gen.json" \
      || fail "generate's LF target is not 12 cells wide"
    "$lfgen" rollout --spec "$spec" --fidelity lf --steps 300 --seed 4 > "$work/r1.json" || fail "rollout"
    "$lfgen" rollout --spec "$spec" --fidelity lf --steps 300 --seed 4 > "$work/r2.json" || fail "rollout"
    /usr/bin/python3 -c "import json,sys; a,b=(json.load(open(p)) for p in sys.argv[1:]); [d.pop(k, None) for d in (a,b) for k in ('steps_per_second', 'seconds')]; sys.exit(a!=b)" \
      "$work/r1.json" "$work/r2.json" || fail "the same seed gave another rollout"
    "$lfgen" rollout --spec "$spec" --fidelity lf --steps 5 --trace > "$work/trace.jsonl" || fail "rollout --trace"
    "$lfgen" render --spec "$spec" --fidelity lf -o "$work/treasure.png" > /dev/null || fail "render"
    [ -s "$work/treasure.png" ] || fail "render wrote no picture"
    "$lfgen" optimize --spec "$spec" --candidates 2 --width 1 --depth 1 --source-steps 8000 \
      --target-steps 16000 --seed 1 --out "$work/opt" > /dev/null 2>&1 || fail "optimize"
    [ -s "$work/opt/curriculum.json" ] || fail "optimize wrote no curriculum.json"
    "$lfgen" transfer --spec "$spec" --curriculum "$work/opt/curriculum.json" -o "$work/hf.json" > /dev/null \
      || fail "transfer"
    sed 's/classes: \[room, key, chest\]/classes: [room, key, chests]/' "$spec" > "$work/bad.yaml"
    set +e
    "$lfgen" generate "$work/bad.yaml" > /dev/null 2> "$work/bad.err"
    rc=$?
    set -e
    [ "$rc" -eq 2 ] || fail "a bad declaration exited $rc, not 2"
    grep -q "bad.yaml:[0-9]*: lf_dynamics.observation\[0\].classes: 'chests' names no class" "$work/bad.err" \
      || fail "bad declaration message: $(cat "$work/bad.err")"
    # crafter on its declaration (declared_grid) searches the same curriculum as on crafter_grid:
    # the same draws, the same LF training, the same scores.
    sed -e 's/lf: crafter_grid}/lf: declared_grid}/' "$src/src/domains/crafter/crafter.yaml" > "$work/crafter_declared.yaml"
    echo "lf_dynamics: $src/src/domains/crafter/declared/lf_dynamics.yaml" >> "$work/crafter_declared.yaml"
    args=(--candidates 2 --width 1 --depth 1 --source-steps 10000 --target-steps 20000 --seed 2)
    "$lfgen" optimize --spec "$src/src/domains/crafter/crafter.yaml" "${args[@]}" --out "$work/hand" > /dev/null 2>&1 \
      || fail "optimize on crafter_grid"
    "$lfgen" optimize --spec "$work/crafter_declared.yaml" "${args[@]}" --out "$work/declared" > /dev/null 2>&1 \
      || fail "optimize on declared_grid"
    /usr/bin/python3 - "$work/hand/curriculum.json" "$work/declared/curriculum.json" <<'PY' || fail "the declared crafter searched another curriculum"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
assert a["search"]["nodes"], "the search stored no node: the check checked nothing"
assert a == b, "curriculum.json differs"
PY
    # The script that `make check-declared` runs on make run's config works, here on its smoke
    # copy: the experiment on the declaration writes the same summary.json. (At this size nothing
    # is learnt and every LF candidate ties, so this checks the script and the experiment's path
    # through declared_grid; the dynamics are checked step by step in equivalence_test.cc, and
    # make check-declared compares make run's own result.)
    "$src/scripts/check-declared-run.sh" "$lfgen" "$src/configs/crafter_smoke.yaml" \
      "$work/exp_hand" "$work/exp_declared" 2 > "$work/exp.out" 2>&1 \
      || fail "the declared crafter's experiment: $(tail -n 5 "$work/exp.out")"
    grep -q "^lf_dynamics: " "$work/exp_declared/inputs/crafter.yaml" || fail "the experiment's spec is not declared"
    grep -q '"lf_curriculum"' "$work/exp_declared/summary.json" || fail "the experiment summarised no curriculum"
    # pick-place on its declaration (declared_grid, a GoalEnv) trains DQN + HER exactly as on
    # pick_place_grid: the same curve, timing columns aside.
    sed -e 's/lf: pick_place_grid}/lf: declared_grid}/' "$src/src/domains/pick_place/pick_place.yaml" > "$work/pp_declared.yaml"
    echo "lf_dynamics: $src/src/domains/pick_place/declared/lf_dynamics.yaml" >> "$work/pp_declared.yaml"
    args=(--fidelity lf --algo her --steps 3000 --seed 3)
    "$lfgen" train --spec "$src/src/domains/pick_place/pick_place.yaml" "${args[@]}" --out "$work/pp_hand" > /dev/null 2>&1 \
      || fail "train --algo her on pick_place_grid"
    "$lfgen" train --spec "$work/pp_declared.yaml" "${args[@]}" --out "$work/pp_declared" > /dev/null 2>&1 \
      || fail "train --algo her on declared_grid"
    /usr/bin/python3 - "$work/pp_hand/curve.csv" "$work/pp_declared/curve.csv" <<'PY' || fail "HER trained another run on the declared pick-place"
import csv, sys
a, b = ([{k: v for k, v in r.items() if k not in ("wall_seconds", "steps_per_second")}
         for r in csv.DictReader(open(p))] for p in sys.argv[1:])
assert len(a) >= 50, f"{len(a)} episodes: the check checked little"
assert a == b, "curve.csv differs"
PY
    sed 's/floor_probability: 0.3}/floor_probability: 1.3}/' "$src/src/domains/pick_place/declared/lf_dynamics.yaml" > "$work/pp_bad.yaml"
    sed "s#^lf_dynamics: .*#lf_dynamics: $work/pp_bad.yaml#" "$work/pp_declared.yaml" > "$work/pp_bad_spec.yaml"
    set +e
    "$lfgen" generate "$work/pp_bad_spec.yaml" > /dev/null 2> "$work/pp_bad.err"
    rc=$?
    set -e
    [ "$rc" -eq 2 ] || fail "a bad pick-place declaration exited $rc, not 2"
    grep -q "pp_bad.yaml:[0-9]*: lf_dynamics.entities\[2\].on.floor_probability: must be a probability in \[0, 1\]" "$work/pp_bad.err" \
      || fail "bad pick-place declaration message: $(cat "$work/pp_bad.err")"
    ;;
  optimize_jobs)
    args=(--spec "$src/src/domains/crafter/crafter.yaml" --candidates 3 --width 2 --depth 2
          --source-steps 20000 --target-steps 40000)
    "$lfgen" optimize "${args[@]}" --seed 3 --jobs 1 --out "$work/j1" > /dev/null 2>&1
    "$lfgen" optimize "${args[@]}" --seed 3 --jobs 2 --out "$work/j2" > /dev/null 2>&1
    cmp "$work/j1/curriculum.json" "$work/j2/curriculum.json" || fail "curriculum.json differs between 1 and 2 jobs"
    nodes=$(/usr/bin/python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['search']['nodes']))" "$work/j1/curriculum.json")
    [ "$nodes" -eq 10 ] || fail "expected 1 + 3 + 2 * 3 = 10 nodes in the search history, got $nodes"
    "$lfgen" optimize "${args[@]}" --seed 4 --out "$work/s4" > /dev/null 2>&1
    if cmp -s "$work/j1/curriculum.json" "$work/s4/curriculum.json"; then fail "another seed gave the same search"; fi
    ;;
  train_resume)
    echo "checkpoint_every: 16384" > "$work/agent.yaml"  # a checkpoint every 2 updates
    args=(train --spec "$src/src/domains/crafter/crafter.yaml" --fidelity lf --algo ppo
          --steps 200000 --seed 5 --eval-every 50000 --eval-episodes 4 --config "$work/agent.yaml")
    "$lfgen" "${args[@]}" --out "$work/full" > /dev/null 2>&1
    for n in 3 7 5; do
      LFGEN_KILL_AT=train_update:$n "$lfgen" "${args[@]}" --out "$work/cut" > /dev/null 2>&1 \
        && fail "lfgen train was not killed at update $n"
      [ -f "$work/cut/result.json" ] && fail "a run killed at update $n wrote result.json"
    done
    "$lfgen" "${args[@]}" --out "$work/cut" > /dev/null 2>&1
    strip() { cut -d, -f1-9,12- "$1"; }  # curve.csv less its wall-clock columns
    cmp <(strip "$work/full/curve.csv") <(strip "$work/cut/curve.csv") || fail "resumed curve.csv differs"
    cmp "$work/full/eval.csv" "$work/cut/eval.csv" || fail "resumed eval.csv differs"
    /usr/bin/python3 -c "import json,sys; a,b=(json.load(open(p)) for p in sys.argv[1:]); [d.pop('wall_seconds') for d in (a,b)]; sys.exit(a!=b)" \
      "$work/full/result.json" "$work/cut/result.json" || fail "resumed result.json differs"
    ;;
  optimize_resume)
    args=(optimize --spec "$src/src/domains/crafter/crafter.yaml" --candidates 3 --width 2 --depth 2
          --source-steps 20000 --target-steps 40000 --seed 3)
    "$lfgen" "${args[@]}" --out "$work/full" > /dev/null 2>&1
    for n in 1 3 2; do
      LFGEN_KILL_AT=search_node:$n "$lfgen" "${args[@]}" --out "$work/cut" > /dev/null 2>&1 \
        && fail "lfgen optimize was not killed at node $n"
      [ -f "$work/cut/curriculum.json" ] && fail "a search killed at node $n wrote curriculum.json"
    done
    "$lfgen" "${args[@]}" --out "$work/cut" > /dev/null 2>&1
    cmp "$work/full/curriculum.json" "$work/cut/curriculum.json" || fail "resumed search differs"
    ls "$work/cut/nodes/"*.policy > /dev/null 2>&1 && fail "a finished search left policies behind"
    ;;
  experiment_mpi)
    "$lfgen" experiment "$work/tiny.yaml" --out "$work/one" --quiet --no-plot > /dev/null
    mpirun --allow-run-as-root --oversubscribe -np 2 \
      "$lfgen" experiment "$work/tiny.yaml" --out "$work/two" --quiet --no-plot > "$work/mpi.out"
    cmp "$work/one/summary.json" "$work/two/summary.json" || fail "2-rank summary differs from the 1-process one"
    grep -q "| scratch | 2 |" "$work/mpi.out" || fail "rank 0 did not print the table"
    ;;
  experiment_jobs)
    sed -e 's/^conditions: .*/conditions: [scratch, lf_curriculum, random]/' \
        -e 's/target_steps: 150000/target_steps: 60000/' "$work/tiny.yaml" > "$work/duo.yaml"
    "$lfgen" experiment "$work/duo.yaml" --out "$work/j1" --jobs 1 --quiet --no-plot > /dev/null
    "$lfgen" experiment "$work/duo.yaml" --out "$work/j2" --jobs 2 --quiet --no-plot > /dev/null
    cmp "$work/j1/summary.json" "$work/j2/summary.json" || fail "summary.json differs between 1 and 2 jobs"
    ;;
  experiment_teacher)
    sed -e 's/^conditions: .*/conditions: [scratch, teacher_lf, teacher_uniform]/' \
        -e 's/^seeds: 2/seeds: 1/' \
        -e "s|agent: hf_agent.yaml|agent: $work/teacher_agent.yaml|" \
        "$work/tiny.yaml" > "$work/teacher.yaml"
    echo "teacher: {sources: 2, window: 10, epsilon: 0.2, cap: 20000}" >> "$work/teacher.yaml"
    printf 'stop: {threshold: 0.1, min_episodes: 20}\ncheckpoint_every: 30000\n' \
      > "$work/teacher_agent.yaml"
    "$lfgen" experiment "$work/teacher.yaml" --out "$work/full" --quiet --no-plot > /dev/null
    check_trainer_threshold "$work/full/summary.json"
    /usr/bin/python3 - "$work/full/summary.json" <<'PY' || fail "the teacher's report"
import json, sys
runs = json.load(open(sys.argv[1]))["runs"]
assert "teacher" not in runs["scratch"][0], runs["scratch"][0]
for cond in ("teacher_lf", "teacher_uniform"):
    r = runs[cond][0]
    tasks = r["teacher"]["tasks"]
    assert len(tasks) == 3 and tasks[-1]["target"], tasks
    assert all(t["draws"] > 0 for t in tasks), tasks
    assert all(t["steps"] <= 20000 for t in tasks[:-1]), tasks
    assert r["source_steps_hf"] == sum(t["steps"] for t in tasks[:-1]), r
    assert r["source_steps"] == 0, r
assert runs["teacher_lf"][0]["teacher"]["tasks"][0]["prior"] == 2, runs["teacher_lf"]
PY
    grep -q "^teacher_lf seed 0: .*target: [0-9]* draws" "$work/full/summary.md" ||
      fail "summary.md lists no teacher draws"
    # Killed after the 2nd node of the LF search, then every 20, 30, 40, ... updates (the HF runs
    # checkpoint every 30000 steps, so each session gets further) until a session ends it.
    LFGEN_KILL_AT=search_node:2 "$lfgen" experiment "$work/teacher.yaml" --out "$work/cut" \
      --quiet --no-plot > /dev/null 2>&1 && fail "the run was not killed at search_node:2"
    kills=0
    until LFGEN_KILL_AT=train_update:$((20 + 10 * kills)) "$lfgen" experiment \
        "$work/teacher.yaml" --out "$work/cut" --quiet --no-plot > /dev/null 2>&1; do
      kills=$((kills + 1))
      [ "$kills" -lt 50 ] || fail "the killed experiment never ended"
    done
    [ "$kills" -gt 1 ] || fail "the experiment was killed only $kills times in its HF runs"
    "$lfgen" experiment "$work/teacher.yaml" --out "$work/cut" --quiet --no-plot > /dev/null
    cmp "$work/full/summary.json" "$work/cut/summary.json" || fail "resumed teacher experiment differs"
    ;;
  experiment_resume)
    "$lfgen" experiment "$work/tiny.yaml" --out "$work/full" --quiet --no-plot > /dev/null
    check_trainer_threshold "$work/full/summary.json"
    # Killed (SIGKILL: nothing is cleaned up) after the 2nd node of the first LF search, then
    # after the 40th update of the HF runs, then run to the end: the same summary.
    for kill in search_node:2 train_update:40; do
      LFGEN_KILL_AT=$kill "$lfgen" experiment "$work/tiny.yaml" --out "$work/cut" --quiet --no-plot \
        > /dev/null 2>&1 && fail "the run was not killed at $kill"
      [ -f "$work/cut/summary.json" ] && fail "the run killed at $kill wrote a summary"
    done
    ls "$work/cut/lf/seed_0/nodes/"node_*.json > /dev/null || fail "no search node was kept"
    "$lfgen" experiment "$work/tiny.yaml" --out "$work/cut" --quiet --no-plot > /dev/null
    cmp "$work/full/summary.json" "$work/cut/summary.json" || fail "resumed experiment differs"
    # A finished experiment is not run again: the same command is quick and changes nothing.
    before=$(stat -c %Y "$work/cut/runs/scratch/seed_0/result.json")
    "$lfgen" experiment "$work/tiny.yaml" --out "$work/cut" --quiet --no-plot > /dev/null
    [ "$(stat -c %Y "$work/cut/runs/scratch/seed_0/result.json")" = "$before" ] || fail "a finished run ran again"
    cmp "$work/full/summary.json" "$work/cut/summary.json" || fail "re-run changed the summary"
    # Archived without checkpoints (tools/archive_experiment.sh), with one run as if cut inside
    # it: the archive leaves that run out, and the same command trains it alone, from its start,
    # to the same summary.
    cp -r "$work/full" "$work/partial"
    rm "$work/partial/runs/random/seed_1/result.json"
    bash "$src/tools/archive_experiment.sh" "$work/partial" "$work/archive" > /dev/null
    [ -z "$(find "$work/archive" -name checkpoint.bin -o -name lfgen.lock)" ] ||
      fail "the archive holds checkpoints or locks"
    [ -e "$work/archive/runs/random/seed_1" ] && fail "the archive holds an unfinished run"
    "$lfgen" experiment "$work/tiny.yaml" --out "$work/archive" --quiet --no-plot > /dev/null
    trained=$(cd "$work/archive" && find . -name checkpoint.bin | sort | tr '\n' ' ')
    [ "$trained" = "./runs/random/seed_1/checkpoint.bin " ] ||
      fail "the archive's finished runs were trained again, or the cut one was not: $trained"
    cmp "$work/full/summary.json" "$work/archive/summary.json" || fail "the archive's summary differs"
    bash "$src/tools/archive_experiment.sh" "$work/partial" "$work/archive" > /dev/null 2>&1 &&
      fail "an archive over a folder that is not empty was accepted"
    ;;
  experiment_race)
    # lf_raced beside scratch and the searched curriculum: the race's files, its charges in the
    # time to threshold, and a race killed inside a rung ends with the same summary.
    sed -e 's/^conditions: .*/conditions: [scratch, lf_curriculum, lf_raced]/' -e 's/^seeds: 2/seeds: 1/' \
        "$work/tiny.yaml" > "$work/race.yaml"
    echo "race: {candidates: 2, rung_steps: 20000, eta: 2}" >> "$work/race.yaml"
    "$lfgen" experiment "$work/race.yaml" --out "$work/full" --quiet --no-plot > /dev/null
    check_trainer_threshold "$work/full/summary.json"
    /usr/bin/python3 - "$work/full" <<'PY' || fail "the race's record"
import json, os, sys
out = sys.argv[1]
race = json.load(open(os.path.join(out, "runs/lf_raced/seed_0/race.json")))
r = json.load(open(os.path.join(out, "summary.json")))["runs"]["lf_raced"][0]
assert r["race_winner"] == race["winner"] and r["race_overhead_steps"] == race["overhead"], (r, race)
assert race["overhead"] == sum(race["charged"]) and race["charged"][race["winner"]] == 0, race
assert len(race["charged"]) == 3 and race["overhead"] > 0, race  # scratch and two LF curricula
assert race["rungs"][0]["budget"] == 20000 and len(race["rungs"][0]["standings"]) == 3, race
scratch = json.load(open(os.path.join(out, "runs/lf_raced/seed_0/candidate_0/hf_curriculum.json")))
assert len(scratch["tasks"]) == 1, scratch  # candidate 0 is no curriculum
PY
    # The searches and the other runs copied, so that the kills fall inside the race.
    cp -r "$work/full" "$work/cut"
    rm -r "$work/cut/runs/lf_raced" "$work/cut/summary.json"
    for kill in train_update:4 train_update:9; do
      LFGEN_KILL_AT=$kill "$lfgen" experiment "$work/race.yaml" --out "$work/cut" --quiet --no-plot \
        > /dev/null 2>&1 && fail "the race was not killed at $kill"
    done
    "$lfgen" experiment "$work/race.yaml" --out "$work/cut" --quiet --no-plot > /dev/null
    cmp "$work/full/summary.json" "$work/cut/summary.json" || fail "the resumed race's summary differs"
    cmp "$work/full/runs/lf_raced/seed_0/race.json" "$work/cut/runs/lf_raced/seed_0/race.json" ||
      fail "the resumed race differs"
    ;;
  experiment_evaluation)
    cat > "$work/eval_agent.yaml" <<YAML
stop: {source: evaluation, eval_every: 10000, eval_episodes: 8, eval_policy: stochastic, threshold: 0.3}
YAML
    sed -e "s|agent: hf_agent.yaml|agent: eval_agent.yaml\n  stop_at_threshold: true|" \
        -e "s|  eval: {every: 30000, episodes: 8}||" \
        -e "s|^lf:|lf:\n  agent: eval_agent.yaml|" \
        -e 's/^seeds: 2/seeds: 1/' -e 's/^conditions: .*/conditions: [scratch, lf_curriculum, handcrafted]/' \
        "$work/tiny.yaml" > "$work/eval.yaml"
    "$lfgen" experiment "$work/eval.yaml" --out "$work/e" --quiet --no-plot > /dev/null
    /usr/bin/python3 - "$work/e" <<'PY' || fail "a task's threshold is not its first passing evaluation"
import csv, json, os, sys
out = sys.argv[1]
summary = json.load(open(os.path.join(out, "summary.json")))
for cond, per_seed in summary["runs"].items():
    for r in per_seed:
        run = os.path.join(out, "runs", cond, "seed_0")
        result = json.load(open(os.path.join(run, "result.json")))
        rows = list(csv.DictReader(open(os.path.join(run, "eval.csv"))))
        for i, task in enumerate(result["tasks"]):
            mine = [r for r in rows if int(r["task"]) == i]
            assert mine and int(mine[0]["task_step"]) == 0, (cond, i, "not evaluated from step 0")
            passed = [int(r["task_step"]) for r in mine if float(r["success_rate"]) > 0.3]
            expected = passed[0] if passed else None
            assert task["steps_to_threshold"] == expected, (cond, i, task, expected)
            if expected is not None:
                assert task["steps"] == expected, (cond, i, "did not stop at its threshold")
# summary.md names the curriculum the LF search chose, task by task, the target last.
md = open(os.path.join(out, "summary.md")).read().splitlines()
lf = json.load(open(os.path.join(out, "lf", "seed_0", "curriculum.json")))
line = [l for l in md if l.startswith("LF curriculum (seed 0): ")]
assert len(line) == 1, "summary.md names no LF curriculum"
assert line[0].count(" -> ") == len(lf["tasks"]) - 1, (line, lf["tasks"])
assert f"score {lf['score']})." in line[0], line
PY
    check_trainer_threshold "$work/e/summary.json"
    ;;
  fidelity_resume)
    # One update every 8192 steps, a checkpoint at each: 3 updates per run, 6 runs.
    cat > "$work/fid_agent.yaml" <<YAML
stop: {threshold: 0.1, min_episodes: 20}
checkpoint_every: 8192
YAML
    cat > "$work/fidelity.yaml" <<YAML
tasks: 3
seed: 1
transfer: 2
lf: {agent: fid_agent.yaml, steps: 24576, source_steps: 16384}
hf: {agent: fid_agent.yaml, steps: 24576, source_steps: 16384}
YAML
    # The crafter spec with a navigate target, so that the tiny budgets reach the target in
    # the transfer pairs (the craft target takes ~3e5 steps).
    sed -e 's/^  goal: craft$/  goal: navigate/' "$src/src/domains/crafter/crafter.yaml" > "$work/nav.yaml"
    grep -q "^  goal: navigate$" "$work/nav.yaml" || fail "the navigate spec was not made"
    args=(fidelity --spec "$work/nav.yaml" --config "$work/fidelity.yaml" --quiet)
    "$lfgen" "${args[@]}" --out "$work/full" > /dev/null
    [ "$(head -c 4 "$work/full/fidelity.png" | tail -c 3)" = "PNG" ] || fail "no fidelity.png"
    for kill in train_update:5 train_update:4; do
      LFGEN_KILL_AT=$kill "$lfgen" "${args[@]}" --out "$work/cut" > /dev/null 2>&1 \
        && fail "lfgen fidelity was not killed at $kill"
      [ -f "$work/cut/fidelity.json" ] && fail "the run killed at $kill wrote a report"
    done
    "$lfgen" "${args[@]}" --out "$work/cut" > /dev/null
    cmp "$work/full/fidelity.json" "$work/cut/fidelity.json" || fail "resumed fidelity.json differs"
    cmp <(grep -v "wall-clock" "$work/full/fidelity.md") <(grep -v "wall-clock" "$work/cut/fidelity.md") \
      || fail "resumed fidelity.md differs"
    /usr/bin/python3 - "$work/full/fidelity.json" <<'PY' || fail "fidelity.json is not the trainer's"
import json, sys
r = json.load(open(sys.argv[1]))
assert len(r["tasks"]) == 3, r["tasks"]
n = 0
for t in r["tasks"]:
    for f in ("lf", "hf"):
        s = t[f]
        if s["censored"]:
            assert s["trainer_steps_to_threshold"] is None, (t["index"], f, s)
        else:
            assert s["trainer_steps_to_threshold"] == s["steps_to_threshold"], (t["index"], f, s)
            n += 1
assert n > 0, "no run reached the threshold: the check checked nothing"
q = r["qualification"]
assert q["tasks"] == 3 and q["lf_faster"] == sum(t["lf_faster"] for t in r["tasks"]), q
assert "spearman" in r["difficulty_agreement"], r
# Transfer pairs: sources 0 and 1 (j * 3 / 2), each the source's steps and then the target's,
# the target's steps to threshold the trainer's, the cost counting the source's steps.
a = r["transfer_agreement"]
assert [p["source"] for p in a["pairs"]] == [0, 1], a["pairs"]
assert a["n"] == 2 and a["source_budgets"] == {"lf": 16384, "hf": 16384}, a
m = 0
for p in a["pairs"]:
    for f in ("lf", "hf"):
        s = p[f]
        assert 0 < s["source_steps"] <= 16384, (p, f)
        if s["censored"]:
            assert s["trainer_steps_to_threshold"] is None and s["steps_to_threshold_with_source"] is None, (p, f)
            assert not s["helps"], (p, f)
        else:
            assert s["trainer_steps_to_threshold"] == s["target_steps_to_threshold"], (p, f)
            assert s["steps_to_threshold_with_source"] == s["source_steps"] + s["target_steps_to_threshold"], (p, f)
            m += 1
assert m > 0, "no transfer pair reached the threshold: the check checked nothing"
for f in ("lf", "hf"):
    t = a["scratch"][f]
    assert t["censored"] or t["trainer_steps_to_threshold"] == t["steps_to_threshold"], (f, t)
assert a["helps"]["agree"] == sum(p["lf"]["helps"] == p["hf"]["helps"] for p in a["pairs"]), a
PY
    # Finished: the same command trains nothing again.
    before=$(stat -c %Y "$work/cut/runs/hf/task_0/result.json")
    "$lfgen" "${args[@]}" --out "$work/cut" > /dev/null
    [ "$(stat -c %Y "$work/cut/runs/hf/task_0/result.json")" = "$before" ] || fail "a finished run ran again"
    cmp "$work/full/fidelity.json" "$work/cut/fidelity.json" || fail "re-run changed the report"
    # Bad inputs: exit status 2 and one line naming the problem.
    expect_2() {  # expect_2 PATTERN ARGS...
      local pattern=$1; shift
      set +e; "$lfgen" "$@" > /dev/null 2> "$work/err"; local rc=$?; set -e
      [ "$rc" -eq 2 ] || fail "lfgen $* exited $rc, not 2"
      [ "$(wc -l < "$work/err")" -eq 1 ] || fail "lfgen $* printed more than one line: $(cat "$work/err")"
      grep -q -- "$pattern" "$work/err" || fail "lfgen $* did not say '$pattern': $(cat "$work/err")"
    }
    echo "taks: 3" > "$work/bad.yaml"
    expect_2 "taks: unknown key" fidelity --spec "$src/src/domains/crafter/crafter.yaml" --config "$work/bad.yaml" --out "$work/bad"
    expect_2 "does not exist" fidelity --spec "$work/none.yaml" --out "$work/bad"
    expect_2 "does not exist" fidelity --spec "$src/src/domains/crafter/crafter.yaml" --config "$work/none.yaml" --out "$work/bad"
    sed -e 's/seed: 1/seed: 2/' "$work/fidelity.yaml" > "$work/other.yaml"
    expect_2 "another config" fidelity --spec "$src/src/domains/crafter/crafter.yaml" --config "$work/other.yaml" --out "$work/full"
    ;;
  fidelity_calibrate)
    cat > "$work/fid_agent.yaml" <<YAML
stop: {threshold: 0.1, min_episodes: 20}
checkpoint_every: 8192
YAML
    cat > "$work/fidelity.yaml" <<YAML
tasks: 3
seed: 1
transfer: 1
lf: {agent: fid_agent.yaml, steps: 16384, source_steps: 8192}
hf: {agent: fid_agent.yaml, steps: 16384, source_steps: 8192}
YAML
    spec="$src/src/domains/crafter/crafter.yaml"
    args=(fidelity --spec "$spec" --config "$work/fidelity.yaml" --quiet --no-plot
          --calibrate "wall.width+wall.height=0.25,0.2")
    "$lfgen" "${args[@]}" --out "$work/full" > /dev/null
    cand="$work/full/calibrate/wall.width+wall.height=0.2"
    [ -f "$cand/runs/lf/task_0/result.json" ] || fail "the candidate's LF runs are not in its folder"
    [ -f "$cand/runs/lf/transfer_0/result.json" ] || fail "the candidate's transfer pair is not in its folder"
    [ -e "$cand/runs/hf" ] && fail "the candidate trained HF runs of its own"
    [ -e "$work/full/calibrate/wall.width+wall.height=0.25" ] && fail "the spec's own X ran again"
    /usr/bin/python3 - "$work/full" <<'PY' || fail "calibration.json is not as documented"
import json, os, sys
d = sys.argv[1]
c = json.load(open(os.path.join(d, "calibration.json")))
assert c["parameters"] == "wall.width+wall.height", c
assert c["spec_x"] == {"wall.width": 0.25, "wall.height": 0.25}, c
# Transfer agreement when a candidate has it defined (the tiny budgets may censor every pair).
defined = any(k["transfer_agreement"]["spearman"] is not None for k in c["candidates"])
assert c["criterion"] == ("transfer_agreement" if defined else "difficulty_agreement"), c
assert c["best"] is not None, "no X chosen: the check checked nothing"
assert [k["x"] for k in c["candidates"]] == [0.25, 0.2], c
main = json.load(open(os.path.join(d, "fidelity.json")))
cand = json.load(open(os.path.join(d, "calibrate", "wall.width+wall.height=0.2", "fidelity.json")))
assert c["candidates"][0]["difficulty_agreement"] == main["difficulty_agreement"], c
assert c["candidates"][1]["difficulty_agreement"] == cand["difficulty_agreement"], c
assert cand["discretization"] == {"wall.width": 0.2, "wall.height": 0.2}, cand
# The HF side is the same runs: every HF figure of the candidate is the main report's.
for a, b in zip(main["tasks"], cand["tasks"]):
    assert a["hf"] == b["hf"] and a["hf_task"] == b["hf_task"], (a, b)
    assert a["lf_task"] != b["lf_task"], (a, b)  # other LF cells
for a, b in zip(main["transfer_agreement"]["pairs"], cand["transfer_agreement"]["pairs"]):
    assert a["hf"] == b["hf"], (a, b)
best = c["best"]["x"]
assert best in (0.25, 0.2), c
rhos = [k[c["criterion"]]["spearman"] for k in c["candidates"]]
assert c["best"]["agreement"]["spearman"] == max(r for r in rhos if r is not None), c
assert c["generate"].endswith("--discretization wall.width+wall.height=%g" % best), c
PY
    # Killed before the candidate, then inside its LF runs (the main report's runs are read
    # back, not trained, so the 3rd update is the candidate's), and run again: the same files.
    for kill in fidelity_candidate:1 train_update:3; do
      LFGEN_KILL_AT=$kill "$lfgen" "${args[@]}" --out "$work/cut" > /dev/null 2>&1 \
        && fail "lfgen fidelity --calibrate was not killed at $kill"
      [ -f "$work/cut/calibration.json" ] && fail "the run killed at $kill wrote calibration.json"
    done
    [ -f "$work/cut/calibrate/wall.width+wall.height=0.2/runs/lf/task_0/config.json" ] \
      || fail "the second kill did not land inside the candidate's runs"
    "$lfgen" "${args[@]}" --out "$work/cut" > /dev/null
    for f in calibration.json fidelity.json "calibrate/wall.width+wall.height=0.2/fidelity.json"; do
      cmp "$work/full/$f" "$work/cut/$f" || fail "resumed $f differs"
    done
    cmp "$work/full/calibration.md" "$work/cut/calibration.md" || fail "resumed calibration.md differs"
    # The chosen X back into LF_Gen.
    best=$(/usr/bin/python3 -c "import json,sys; print('%g' % json.load(open(sys.argv[1]))['best']['x'])" "$work/full/calibration.json")
    "$lfgen" generate "$spec" --discretization "wall.width+wall.height=$best" -o "$work/gen.json"
    /usr/bin/python3 - "$work/gen.json" "$best" <<'PY' || fail "generate did not take the X"
import json, sys
g = json.load(open(sys.argv[1]))
x = float(sys.argv[2])
assert g["mapping"]["arena"]["width"]["k"] == x and g["mapping"]["arena"]["height"]["k"] == x, g["mapping"]
assert g["lf"]["classes"]["wall"]["width"]["range"][1] == round(3.0 / x), g["lf"]["classes"]["wall"]
PY
    expect_2() {  # expect_2 PATTERN ARGS...
      local pattern=$1; shift
      set +e; "$lfgen" "$@" > /dev/null 2> "$work/err"; local rc=$?; set -e
      [ "$rc" -eq 2 ] || fail "lfgen $* exited $rc, not 2"
      [ "$(wc -l < "$work/err")" -eq 1 ] || fail "lfgen $* printed more than one line: $(cat "$work/err")"
      grep -q -- "$pattern" "$work/err" || fail "lfgen $* did not say '$pattern': $(cat "$work/err")"
    }
    base=(fidelity --spec "$spec" --config "$work/fidelity.yaml" --quiet --no-plot --out "$work/bad")
    expect_2 "is not a number" "${base[@]}" --calibrate "wall.width=0.25,x"
    expect_2 "no such CLASS.PARAM" "${base[@]}" --calibrate "wall.depth=0.25"
    expect_2 "no '='" "${base[@]}" --calibrate "wall.width"
    expect_2 "wall.width = 5" "${base[@]}" --calibrate "wall.width=0.25,5"
    # A candidate under which a drawn task's LF twin is not a valid task (task 1's 1.75 m x 3 m
    # arena becomes 2 x 4 cells at 0.75 m per cell).
    expect_2 "choose another X" "${base[@]}" --calibrate "wall.width+wall.height=0.25,0.75"
    [ -e "$work/bad" ] && fail "a refused --calibrate created its folder"
    expect_2 "one value" generate "$spec" --discretization "wall.width=0.25,0.5"
    expect_2 "kept as it is" generate "$spec" --discretization "tree.count=1"
    ;;
  concurrent_writers)
    # Each pair is started at the same moment; each run lasts seconds, the refusal comes within
    # one, so they overlap. The folder that is left equals a run made alone. On a loaded machine
    # the second may start only after the first has finished, and then reads its result back
    # (both exit 0): such a try says nothing about the lock, so the pair starts again in a fresh
    # folder, up to 6 times, until they overlap.
    together() {  # together NAME ARGS...: two `lfgen ARGS --out $work/NAME` at once
      local name=$1; shift
      local p1 p2 s1 s2 codes try
      for try in 1 2 3 4 5 6; do
        rm -rf "${work:?}/$name"
        "$lfgen" "$@" --out "$work/$name" > "$work/$name.out1" 2> "$work/$name.err1" & p1=$!
        "$lfgen" "$@" --out "$work/$name" > "$work/$name.out2" 2> "$work/$name.err2" & p2=$!
        s1=0 s2=0
        wait $p1 || s1=$?
        wait $p2 || s2=$?
        codes="$s1 $s2"
        [ "$codes" = "0 0" ] || break
      done
      [ "$codes" != "0 0" ] || fail "$name: the two runs never overlapped in 6 tries"
      [ "$codes" = "0 2" ] || [ "$codes" = "2 0" ] || fail "$name: exit statuses $codes, expected one 0 and one 2"
      local err=$work/$name.err1 pid=$p1
      [ "$s2" = 2 ] && err=$work/$name.err2 && pid=$p2
      [ "$(wc -l < "$err")" = 1 ] || fail "$name: the refusal is not one line: $(cat "$err")"
      grep -q "folder '$work/$name' is being written by process $([ "$pid" = "$p1" ] && echo "$p2" || echo "$p1"):" "$err" \
        || fail "$name: the refusal does not name the folder and the holder: $(cat "$err")"
    }
    spec=$src/src/domains/crafter/crafter.yaml
    train=(train --spec "$spec" --fidelity lf --algo ppo --steps 60000 --seed 5)
    together train "${train[@]}"
    "$lfgen" "${train[@]}" --out "$work/train_alone" > /dev/null 2>&1
    strip() { cut -d, -f1-9,12- "$1"; }  # curve.csv less its wall-clock columns
    cmp <(strip "$work/train/curve.csv") <(strip "$work/train_alone/curve.csv") || fail "the curve.csv left differs from a run alone"
    optimize=(optimize --spec "$spec" --candidates 2 --width 1 --depth 1 --source-steps 20000 --target-steps 40000 --seed 3)
    together search "${optimize[@]}"
    "$lfgen" "${optimize[@]}" --out "$work/search_alone" > /dev/null 2>&1
    cmp "$work/search/curriculum.json" "$work/search_alone/curriculum.json" || fail "the curriculum.json left differs from a search alone"
    sed -e 's/^seeds: .*/seeds: 1/' -e 's/^conditions: .*/conditions: [scratch, lf_curriculum]/' \
        -e 's/target_steps: 150000/target_steps: 60000/' "$work/tiny.yaml" > "$work/solo.yaml"
    together exp experiment "$work/solo.yaml" --quiet --no-plot
    "$lfgen" experiment "$work/solo.yaml" --quiet --no-plot --out "$work/exp_alone" > /dev/null
    cmp "$work/exp/summary.json" "$work/exp_alone/summary.json" || fail "the summary.json left differs from an experiment alone"
    ;;
  *) fail "unknown check $check" ;;
esac
echo "PASSED: $check"

"""What a fresh Python process pays for lfgen: `import lfgen` + `lfgen.make(crafter, "lf")` +
reset, and the first use of the pipeline (libtorch's load), each the median of N new processes.

  PYTHONPATH=build/python /usr/bin/python3 bench/python_import_bench.py [--runs 7]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

SRC = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
SPEC = os.path.join(SRC, "src", "domains", "crafter", "crafter.yaml")
PROBE = """
import sys, time
t0 = time.perf_counter()
import lfgen
t1 = time.perf_counter()
env = lfgen.make(sys.argv[1], "lf")
env.reset(seed=0)
t2 = time.perf_counter()
lfgen.train
t3 = time.perf_counter()
print(t1 - t0, t2 - t0, t3 - t2)
"""


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=7)
    a = p.parse_args()
    rows = []
    for _ in range(a.runs):
        start = time.perf_counter()
        out = subprocess.run([sys.executable, "-c", PROBE, SPEC], capture_output=True, text=True,
                             check=True).stdout.split()
        rows.append([*map(float, out), time.perf_counter() - start])
    med = [statistics.median(r[i] for r in rows) for i in range(4)]
    print(json.dumps({"runs": a.runs, "import_s": round(med[0], 3),
                      "import_and_make_s": round(med[1], 3),
                      "pipeline_first_use_s": round(med[2], 3),
                      "process_wall_s": round(med[3], 3)}))


if __name__ == "__main__":
    main()

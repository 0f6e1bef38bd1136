#!/usr/bin/env bash
# The Python package installed the two ways README gives, each checked by importing it from a
# clean interpreter outside the source and build trees:
#   cmake --install BUILD --component python --prefix TMP   (site-packages under TMP)
#   pip install --no-build-isolation --no-deps SRC          (in a venv with Debian's packages)
# Usage: install_check.sh BUILD_DIR SOURCE_DIR WORK_DIR [cmake|pip]...
set -euo pipefail
build=$1 src=$2 work=$3
shift 3
rm -rf "$work" && mkdir -p "$work"
check='import lfgen, numpy as np, os
assert os.path.dirname(lfgen.__file__).startswith(os.environ["WHERE"]), lfgen.__file__
env = lfgen.make(os.environ["SPEC"], "lf")
obs, info = env.reset(seed=0)
assert obs.shape == (35,) and obs.dtype == np.float32
assert lfgen.train.__module__ == "lfgen._lfgen_rl"  # the pipeline extension is installed too
print("ok", lfgen.__file__)'
spec="$src/src/domains/crafter/crafter.yaml"
for how in "$@"; do
  case "$how" in
    cmake)
      cmake --install "$build" --component python --prefix "$work/prefix" > /dev/null
      site=$(/usr/bin/python3 -c "import os, sysconfig; print(os.path.relpath(sysconfig.get_path('purelib'), sysconfig.get_path('data')))")
      (cd "$work" && PYTHONPATH="$work/prefix/$site" WHERE="$work/prefix" SPEC="$spec" /usr/bin/python3 -c "$check")
      ;;
    pip)
      /usr/bin/python3 -m venv --system-site-packages "$work/venv"
      LFGEN_BUILD_DIR="$build" "$work/venv/bin/pip" install -q --no-build-isolation --no-deps --no-index "$src"
      (cd "$work" && WHERE="$work/venv" SPEC="$spec" "$work/venv/bin/python" -c "$check")
      ;;
    *) echo "unknown install way: $how" >&2; exit 2 ;;
  esac
done

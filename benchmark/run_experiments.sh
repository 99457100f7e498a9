#!/bin/bash
# Regenerates doc/results.md's numbers and pictures: the experiments driver,
# the per-frame plots and the difference-map renders.
#   benchmark/run_experiments.sh [BUILD_DIR] [OUT_DIR] [-- driver options]
# Needs bench_experiments built (cmake --build BUILD_DIR --target bench_experiments),
# the shared data beside the checkout (or DAQM_DATA_DIR), and for the pictures
# Debian's python3-matplotlib, f3d and xvfb (apt-get install python3-matplotlib f3d xvfb).
set -euo pipefail
build=${1:-build}
out=${2:-$build/experiments}
shift $(( $# >= 2 ? 2 : $# ))
[ "${1:-}" = "--" ] && shift
"$build/benchmark/bench_experiments" --out "$out" "$@"
outs=("$out")
if [ $# -eq 0 ]; then
  # The cube is a sharp-edged box: also with its edges as creases (doc/results.md).
  "$build/benchmark/bench_experiments" cube --crease 60 --out "$out/creases"
  outs+=("$out/creases")
fi
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  for o in "${outs[@]}"; do /usr/bin/python3 "$(dirname "$0")/plot_experiments.py" "$o"; done
else
  echo "python3-matplotlib missing: plots skipped" >&2
fi
if command -v f3d >/dev/null && command -v xvfb-run >/dev/null; then
  # Quadrupeds from the side, the others from the front.
  view() { case "$(basename "$1")" in horse*|cat*|lion*) echo 90 ;; *) echo 0 ;; esac; }
  for o in "${outs[@]}"; do
  for ply in "$o"/*-diff-*.ply; do
    # Vertex colours as written (red: the pose-0 mesh is farther from the input, green: nearer).
    xvfb-run -a f3d "$ply" --scalars --comp=-2 --camera-azimuth-angle="$(view "$ply")" --resolution 600,460 \
      --output "${ply%.ply}.png" >/dev/null 2>&1 || echo "f3d failed on $ply" >&2
  done
  for obj in "$o"/*-last.obj; do
    xvfb-run -a f3d "$obj" --edges --camera-azimuth-angle="$(view "$obj")" --resolution 600,460 \
      --output "${obj%.obj}.png" >/dev/null 2>&1 || echo "f3d failed on $obj" >&2
  done
  done
else
  echo "f3d or xvfb-run missing: renders skipped" >&2
fi
echo "results in ${outs[*]} (summary.md, SET.csv, SET-frames.png, *-diff-*.png)"

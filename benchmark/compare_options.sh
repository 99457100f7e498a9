#!/bin/bash
# One row per shared set for one choice of daqm options, judged by the quality table's evaluators
# (../shared/tools: sj.py on the mesh on pose 0, evalq's worst pose over the set): to compare options
# on the sets of ../shared/tools/quality-vs-peers.sh without its peers. Needs ../shared (skips
# without it), python3-numpy and libcgal-dev.
# usage: benchmark/compare_options.sh BUILD/tools/daqm FACES TAG "OPTIONS" [SET ...]
#   OPTIONS containing "reference" mesh pose 0's file alone (the quality table's static mesh),
#   others the whole folder. Meshes and reports in ${WORK:-/tmp/daqm-compare}.
set -u
daqm=$(realpath "$1"); faces=$2; tag=$3; opts=$4; shift 4
here=$(cd "$(dirname "$0")" && pwd); shared=$here/../../shared
[[ -d $shared/data && -d $shared/tools ]] || { echo "../shared is absent: skipped"; exit 0; }
sets=${*:-cube cylinder cheburashka cat-poses lion-poses horse-gallop samba}
work=${WORK:-/tmp/daqm-compare}; mkdir -p "$work"; py=/usr/bin/python3
[[ -x $work/evalq ]] || g++ -O2 -std=c++17 -DNDEBUG -I/usr/include/eigen3 "$shared/tools/evalq.cpp" -o "$work/evalq" -lgmp -lmpfr || exit 1
row() {
  local s=$1 src=$shared/data/$1 out=$work/$1-$tag
  [[ "$opts" == *reference* ]] && src=$src/0000.obj
  # shellcheck disable=SC2086
  "$daqm" remesh "$src" --faces "$faces" $opts --out "$out.obj" --report "$out.json" --quiet >/dev/null 2>&1 || { echo "$s $tag: failed"; return; }
  $py - "$s" "$tag" "$($py "$shared/tools/sj.py" "$out.obj")" "$("$work/evalq" "$out.obj" "$shared/data/$s"/*.obj 2>/dev/null | tail -1)" "$out.json" <<'PY'
import json, sys
s, tag, a, b, r = sys.argv[1], sys.argv[2], json.loads(sys.argv[3]), json.loads(sys.argv[4]), json.load(open(sys.argv[5]))
f = r['fields']
print('%-13s %-8s faces %5d folded %3d <0.2 %3d p5 %.2f worstH %.2f%% dev %.1f thin %d share %.3f' % (s, tag, a['quads'], a['folded'],
      a['below_0_2'], a['scaled_jacobian_p5'], 100 * b['hausdorff_relative'], b['corner_dev_mean_deg'], f.get('thin_part_faces', 0), f.get('thin_part_share', 0)))
PY
}
for s in $sets; do
  row "$s" &
  while (( $(jobs -r | wc -l) >= 2 )); do sleep 0.5; done
done | sort
wait

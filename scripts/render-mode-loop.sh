#!/usr/bin/env bash
# The render mode's moving-frame benchmark of the interactivity issue, run N times in a
# row (default 10): a three-ball cloud, a 60-segment spark inside it and the camera
# turning left, at 800x600, 60 frames a run. Prints each run's median and 95th
# percentile of the moving frame and of its `volume preview` pass (docs/PERFORMANCE.md,
# "the intermittent 20x slow frame"). Extra arguments go to every storm run.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
runs=${RUNS:-10}
cargo build --release --bin storm --bin bolt
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cat > "$dir/c.json" <<'JSON'
{"function": "wyvill", "grid": 64, "balls": [{"center": [0, 1.5, 0], "radius": 0.9}, {"center": [0.8, 1.6, 0.2], "radius": 0.7}, {"center": [-0.7, 1.5, -0.1], "radius": 0.6}]}
JSON
echo "0 down Left" > "$dir/orbit.txt"
target/release/bolt --model spark --start -0.1,1.6,0 --end 0.2,1.2,0.1 --mean-length 0.02 \
  --seed 4 --out "$dir/b.json"
echo "run | frame median ms | frame p95 ms | preview median ms | preview p95 ms"
for i in $(seq "$runs"); do
  FRANKENLAB_VALIDATION=0 target/release/storm --benchmark --mode render --cloud "$dir/c.json" \
    --bolt "$dir/b.json" --script "$dir/orbit.txt" --size 800x600 --frames 60 "$@" \
    > "$dir/run.txt" 2>&1
  frame=$(grep 'wall (frame to frame)' "$dir/run.txt" | awk -F'|' '{print $3 "|" $4}')
  preview=$(grep 'volume preview' "$dir/run.txt" | awk -F'|' '{print $3 "|" $4}')
  echo "$i | $frame | $preview"
done

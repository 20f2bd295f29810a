#!/usr/bin/env bash
# Makes docs/CLOUDS.md's spline-mode pictures, headless: a strike to the ground from
# the grown cumulus (and the same storm in the render mode), a cloud-to-cloud strike
# between two copies of it, and one spline
# placed as the seed's flat editor could (every control point on one screen plane)
# beside the same spline with its points moved in depth, both seen from the side.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
cargo build --quiet --bin storm
storm="$root/target/debug/storm"
work="$root/target/storm-docs"
images="$root/docs/images"
mkdir -p "$work"
common=(--headless --mode spline --size 480x360)

"$storm" "${common[@]}" --grow 2 --strike ground --seed 3 --save "$work/ground.json" \
  --out "$work/ground"
cp "$work/ground/storm-0000.png" "$images/storm-strike-ground.png"
# The same storm in the render mode: the clouds as a medium.
"$storm" --headless --mode render --size 480x270 --storm "$work/ground.json" --out "$work/render"
cp "$work/render/storm-0000.png" "$images/storm-render.png"

jq '.clouds[0]' "$work/ground.json" >"$work/a.json"
jq '.balls |= map(.center |= [.[0] + 10, .[1] + 1.5, .[2] - 2])' "$work/a.json" >"$work/b.json"
"$storm" "${common[@]}" --cloud "$work/a.json" --cloud "$work/b.json" --strike cloud --seed 4 \
  --out "$work/cloud"
cp "$work/cloud/storm-0000.png" "$images/storm-strike-cloud.png"

# The same x and y for both; the flat one keeps z = 0 as a screen-plane editor does.
cat >"$work/flat.json" <<'JSON'
{"order": 4, "resolution": 64, "seed": 5,
 "control": [[0, -0.8, 0], [1.2, -2.0, 0], [-0.8, -3.0, 0], [0.6, -4.0, 0], [0, -5, 0]]}
JSON
cat >"$work/deep.json" <<'JSON'
{"order": 4, "resolution": 64, "seed": 5,
 "control": [[0, -0.8, 0], [1.2, -2.0, 1.6], [-0.8, -3.0, -1.6], [0.6, -4.0, 1.2], [0, -5, 0]]}
JSON
# Left held for 1.3 s turns the camera 1.56 rad about the clouds: a side view, in
# the second frame (at 1.5 s).
printf '0 down Left\n1.3 up Left\n' >"$work/side.txt"
for name in flat deep; do
  "$storm" "${common[@]}" --spline "$work/$name.json" --script "$work/side.txt" --frames 2 \
    --fps 0.6667 --out "$work/$name"
  cp "$work/$name/storm-0001.png" "$images/storm-spline-$name.png"
done

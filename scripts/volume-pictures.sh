#!/usr/bin/env bash
# Makes docs/CLOUDS.md's render-mode pictures, headless: the built-in cumulus in
# sunlight; the same cloud at night lit by a bolt inside it; strikes to the ground and
# between two clouds at night, from the grown cumulus; and two frames of the animated
# strike (its leader, then its first return stroke). Run scripts/storm-pictures.sh
# first: the strikes use its storms.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
cargo build --quiet --release --bin storm
storm="$root/target/release/storm"
work="$root/target/storm-docs"
images="$root/docs/images"
mkdir -p "$work"
# The render mode starts with the axes off.
render=(--headless --mode render --size 480x270)

"$storm" "${render[@]}" --out "$work/day"
cp "$work/day/storm-0000.png" "$images/volume-day.png"

# A bolt that winds through the cumulus, branching.
cat >"$work/inside.json" <<'JSON'
{"order": 3, "resolution": 32, "seed": 2,
 "control": [[-1.7, 0.1, 0.2], [-0.5, 0.6, -0.3], [0.6, 0.2, 0.3], [1.9, 0.0, -0.1]],
 "colors": {"channel": [0.9, 0.9, 1.0], "glow": [0.5, 0.55, 1.0]}}
JSON
"$storm" "${render[@]}" --night --spline "$work/inside.json" --out "$work/night"
cp "$work/night/storm-0000.png" "$images/volume-night.png"

"$storm" "${render[@]}" --night --storm "$work/ground.json" --out "$work/night-ground"
cp "$work/night-ground/storm-0000.png" "$images/volume-strike-ground.png"
"$storm" "${render[@]}" --night --cloud "$work/a.json" --cloud "$work/b.json" --strike cloud \
  --seed 4 --out "$work/night-cloud"
cp "$work/night-cloud/storm-0000.png" "$images/volume-strike-cloud.png"

# 30 frames over the flash's 0.6 s: frame 3 is the leader at half way, frame 6 the
# first return stroke (at 0.12 s).
"$storm" "${render[@]}" --night --storm "$work/ground.json" --animate 30 --out "$work/flash"
cp "$work/flash/storm-0003.png" "$images/volume-leader.png"
cp "$work/flash/storm-0006.png" "$images/volume-stroke.png"

# The README's: what scripts/demo.sh renders without a display, smaller.
"$storm" --headless --mode render --night --strike ground --size 480x270 --out "$work/demo"
cp "$work/demo/storm-0000.png" "$images/volume-strike-demo.png"

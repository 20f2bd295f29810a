#!/usr/bin/env bash
# Makes docs/GLTF.md's pictures: an exported storm (two grown clouds, a strike to the
# ground and a cloud-to-cloud bolt) and the paper's figure, each opened in three.js in
# headless Chromium, after the Khronos validator has checked them. Needs what
# docs/GLTF.md lists (chromium; three, playwright-core and gltf-validator in .tools/).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$root"
cargo build --quiet --bins
bin="$root/target/debug"
work="$root/target/gltf-docs"
images="$root/docs/images"
rm -rf "$work"
mkdir -p "$work"
cd "$work"

ball() { printf '{"center": [%s, %s, %s], "radius": %s}' "$@"; }
cat > cloud-1.json <<JSON
{"function": "wyvill", "grid": 72, "seed": 0, "balls": [
 $(ball -1.6 0 0 1), $(ball -0.4 0.1 0.3 1.25), $(ball 0.9 0 -0.2 1.1), $(ball 2.0 -0.1 0.2 0.85),
 $(ball -0.8 0.9 0 0.9), $(ball 0.5 1.1 0.1 1.0), $(ball 0 0.3 -0.9 0.9)]}
JSON
cat > cloud-2.json <<JSON
{"function": "wyvill", "grid": 72, "seed": 1, "balls": [
 $(ball 6.1 1.2 -1.5 0.9), $(ball 7.3 1.4 -1.3 1.08), $(ball 8.6 1.2 -1.6 0.9),
 $(ball 7.7 2.2 -1.5 0.9), $(ball 6.9 2.0 -1.2 0.72)]}
JSON
for k in 1 2; do
  "$bin/storm" --headless --frames 1 --size 64x48 --cloud "cloud-$k.json" --grow 2 \
    --save "grown-$k.json" --out frames > /dev/null
done
"$bin/bolt" --model paper --three-d --start -0.3,-0.7,0.2 --end 0.4,-6,0.6 \
  --branch-range 20,45 --seed 3 --out ground.json
"$bin/bolt" --model spline --control 1.5,-0.4,0:3.2,-1.2,-0.6:5.0,0.6,-1.0:6.3,0.5,-1.5 \
  --seed 3 --out cloud-to-cloud.json
"$bin/storm" --headless --frames 1 --size 64x48 --cloud grown-1.json --cloud grown-2.json \
  --bolt ground.json --bolt cloud-to-cloud.json --glow-shell --export-gltf storm.glb \
  --out frames > /dev/null
"$bin/raytrace" --scene paper --export-gltf paper.glb > /dev/null
"$bin/raytrace" --scene paper --sides 16 --export-gltf paper-16.glb > /dev/null
node "$root/scripts/gltf-validate.mjs" storm.glb paper.glb paper-16.glb

view="$root/scripts/gltf-view/view.mjs"
node "$view" storm.glb "$images/gltf-storm.png" 1200x760 --bloom 0.6 \
  --camera 3.2,-2.4,15.5:3.2,-2.3,-0.5
node "$view" paper.glb "$images/gltf-paper.png" 700x700 --bloom 0.6
node "$view" paper-16.glb "$images/gltf-tubes.png" 700x500 --bloom 0 --shade \
  --camera -1.15,2.7,0.55:-1.4,2.65,0.1

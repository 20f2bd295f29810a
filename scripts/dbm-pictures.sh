#!/usr/bin/env bash
# Makes docs/DBM.md's pictures: one start above the paper scene's larger sphere, the
# ground as the target; the paper's random walk, DBM without the sphere as an
# obstacle, and DBM around it at eta 1, 2, 2.5 and 4; each rendered by raytrace from
# the side.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
cargo build --quiet --bins
bin="$root/target/debug"
work="$root/target/dbm-docs"
mkdir -p "$work"
start=1.5,4.8,-0.6
sphere=sphere:1.5,0.8,-0.6,0.8
dbm=(--model dbm --start "$start" --grid 96 --radius 0.03 --seed 8)
"$bin/bolt" --model paper --three-d --start "$start" --end 1.5,0,-0.6 --seed 2 --out "$work/walk.json"
"$bin/bolt" "${dbm[@]}" --eta 2.5 --out "$work/free.json"
"$bin/bolt" "${dbm[@]}" --eta 2.5 --obstacle "$sphere" --out "$work/around.json"
for eta in 1 2 4; do
  "$bin/bolt" "${dbm[@]}" --eta "$eta" --obstacle "$sphere" --out "$work/eta$eta.json"
done
for name in walk free around eta1 eta2 eta4; do
  "$bin/raytrace" --bolt "$work/$name.json" --camera 9.5,2.3,-0.9:1.5,2.3,-0.9:0,1,0:38 \
    --size 330x440 --out "$root/docs/images/dbm-$name.png"
done

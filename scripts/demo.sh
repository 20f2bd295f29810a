#!/usr/bin/env bash
# Builds and runs the main demo, a storm: in a window when a display exists (storm's
# render mode at night, the built-in cumulus and a strike to the ground that flashes
# every 2 s, lighting the cloud from inside; M goes to the cloud and spline modes;
# extra arguments go to it), otherwise the same storm rendered headless to a PNG,
# beside the lightning paper's two-strike figure rendered by `raytrace`; their paths
# are printed.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
bash scripts/setup.sh
cargo build --release --bin storm --bin raytrace
storm=(--mode render --night --strike ground)
if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
  exec target/release/storm "${storm[@]}" --animate 30 "$@"
fi
out="$root/target/demo"
mkdir -p "$out"
echo "no display: rendering a storm with storm, and the lightning paper's figure with raytrace"
target/release/storm --headless "${storm[@]}" --size 960x540 --out "$out/storm" >/dev/null
cp "$out/storm/storm-0000.png" "$out/storm.png"
target/release/raytrace --scene paper --size 700x700 --out "$out/raytrace-paper.png"
echo "the images are $out/storm.png and $out/raytrace-paper.png"

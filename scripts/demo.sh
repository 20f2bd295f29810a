#!/usr/bin/env bash
# Builds and runs the main demo, the lightning: in a window when a display exists
# (ex5b, the branching spark with the paper's glow on: G toggles it; extra arguments
# go to it), otherwise the paper's
# two-strike figure rendered by `raytrace` to a PNG, whose path is printed.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
bash scripts/setup.sh
cargo build --release --bin ex5b --bin raytrace
if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
  exec target/release/ex5b --glow "$@"
fi
out="$root/target/demo"
mkdir -p "$out"
echo "no display: rendering the lightning paper's figure with raytrace"
target/release/raytrace --scene paper --size 700x700 --out "$out/raytrace-paper.png"
echo "the image is $out/raytrace-paper.png"

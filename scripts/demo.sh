#!/usr/bin/env bash
# Builds and runs the main demo: in a window when a display exists, otherwise
# headless to PNG frames (and says where they are). Extra arguments go to the program.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
bash scripts/setup.sh
cargo build --release --bin ex1
if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
  exec target/release/ex1 "$@"
fi
out="$root/target/demo"
echo "no display: rendering ex1 headless into $out"
target/release/ex1 --headless --out "$out" "$@"
echo "PNG frames are in $out"

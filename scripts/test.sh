#!/usr/bin/env bash
# Runs every check CI runs: formatting, clippy, all tests and the API docs (Vulkan on lavapipe
# with the validation layer, windows under a private Xvfb). Installs what is missing.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
bash scripts/setup.sh
cargo fmt --all -- --check
cargo clippy --workspace --all-targets --all-features -- -D warnings
cargo test --workspace
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet

#!/usr/bin/env bash
# Times each phase of scripts/test.sh on a fresh clone, as a new user or CI meets it:
#   bash scripts/measure-test-command.sh COMMIT [COMMIT...]
# For each commit: clone this repository into /tmp, check the commit out, and run
# setup.sh, cargo fmt --check, the script's clippy line, the test build, the tests and
# cargo doc, printing "COMMIT PHASE SECONDS rc=CODE" and the total. Run it on an idle
# machine: it compiles everything from scratch (cargo's download cache is kept).
set -uo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
for commit in "$@"; do
  dir=/tmp/frankenlab-fresh-$commit
  rm -rf "$dir"
  git clone -q "$repo" "$dir" && cd "$dir" && git checkout -q "$commit" || exit 1
  clippy=$(grep "^cargo clippy" scripts/test.sh)
  phase() {
    local name=$1; shift
    local start=$(date +%s.%N)
    CI=true "$@" >"/tmp/frankenlab-fresh-$commit-$name.log" 2>&1
    local rc=$?
    printf "%s %s %.0f rc=%s\n" "$commit" "$name" "$(echo "$(date +%s.%N) - $start" | bc)" "$rc"
  }
  begin=$(date +%s.%N)
  phase setup bash scripts/setup.sh
  phase fmt cargo fmt --all -- --check
  phase clippy bash -c "$clippy"
  phase testbuild cargo test --workspace --no-run
  phase testrun cargo test --workspace
  phase doc bash -c 'RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet'
  printf "%s total %.0f target=%s\n" "$commit" "$(echo "$(date +%s.%N) - $begin" | bc)" \
    "$(du -sh target | cut -f1)"
  cd / && rm -rf "$dir"
done

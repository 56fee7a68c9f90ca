#!/usr/bin/env bash
# Runs every suite, prints each one's log, and ends with one line "N passed, M failed".
# Exit status: 0 only when every suite ran and nothing failed.
set -uo pipefail
cd "$(dirname "$0")/.."
logs=$(mktemp -d)
passed=0 failed=0 broken=()

# Sums "test result: ... N passed; M failed" lines (cargo test, wasm-bindgen-test-runner).
count_cargo() {
  local p f
  p=$(grep -Eo '[0-9]+ passed' "$1" | awk '{s+=$1} END {print s+0}')
  f=$(grep -Eo '[0-9]+ failed' "$1" | awk '{s+=$1} END {print s+0}')
  passed=$((passed + p)); failed=$((failed + f))
}

times=()
suite() { # name, command...
  local name=$1 start=$SECONDS; shift
  echo "=== $name: $*"
  if "$@" 2>&1 | tee "$logs/$name.log"; then :; else broken+=("$name"); fi
  times+=("$name $((SECONDS - start)) s")
}

# Format first: a failure here fails the run like a failing test.
suite fmt cargo fmt --all -- --check

# Clippy rides on the builds: clippy-driver compiles the workspace's own crates (cargo's
# RUSTC_WORKSPACE_WRAPPER; dependencies are built by plain rustc), so each crate is compiled
# once, linted and built in the same pass, instead of a clippy check per target and then a
# build. CLIPPY_ARGS is how `cargo clippy -- -D warnings` hands its arguments to the driver.
export RUSTC_WORKSPACE_WRAPPER=clippy-driver
export CLIPPY_ARGS="-D__CLIPPY_HACKERY__warnings__CLIPPY_HACKERY__"

# Native: the lints and tests of every crate (lib, bins, tests, doc tests).
suite native cargo test --workspace --color never
count_cargo "$logs/native.log"

# Every passport export loaded as its tool loads it, by the CLI the native suite built
# (tests/exports/check_exports.py, in the venv `make test` installs): one line per check.
suite exports target/py-exports/bin/python tests/exports/check_exports.py target/debug/gyroarray
passed=$((passed + $(grep -c '^ok   ' "$logs/exports.log"))); failed=$((failed + $(grep -c '^FAIL ' "$logs/exports.log")))

# wasm32: the lints of every crate built for the page or the bench page, then the core checks
# and the wasm API run in Chromium.
export CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner
export CHROMEDRIVER=/usr/bin/chromedriver
suite wasm bash -c 'cargo test --target wasm32-unknown-unknown -p gyroarray-web -p gyroarray-tests -p gyroarray-bench -p gyroarray-bench-web --no-run --color never &&
  cd web && cargo test --target wasm32-unknown-unknown -p gyroarray-web --color never'
count_cargo "$logs/wasm.log"

suite build make --no-print-directory wasm
# The published site, dist/, which tests/e2e/dist.test.mjs serves under a sub-path. Built
# before the test build, which would make cargo relink the page's module.
suite dist make --no-print-directory dist
suite build-test make --no-print-directory wasm-test
# Two test files at a time: each has its own server, browser and page, and a page spends much
# of its time waiting on its worker or a redraw, so two share the two cores.
suite e2e node --test --test-reporter=spec --test-concurrency=2 --test-timeout=300000 tests/e2e/
p=$(grep -E '^ℹ pass [0-9]+' "$logs/e2e.log" | awk '{print $3}')
f=$(grep -E '^ℹ fail [0-9]+' "$logs/e2e.log" | awk '{print $3}')
passed=$((passed + ${p:-0})); failed=$((failed + ${f:-0}))

echo
echo "wall time per suite: $(IFS=,; echo "${times[*]}" | sed 's/,/, /g')"
[ ${#broken[@]} -eq 0 ] || echo "suites that did not finish cleanly: ${broken[*]}"
echo "$passed passed, $failed failed"
[ ${#broken[@]} -eq 0 ] && [ "$failed" -eq 0 ]

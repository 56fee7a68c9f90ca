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

# Format and lints first: a failure here fails the run like a failing test.
suite fmt cargo fmt --all -- --check
suite clippy cargo clippy --workspace --all-targets --color never -- -D warnings
suite clippy-wasm cargo clippy --target wasm32-unknown-unknown -p gyroarray-web -p gyroarray-tests -p gyroarray-bench -p gyroarray-bench-web --all-targets --color never -- -D warnings

suite native cargo test --workspace --color never
count_cargo "$logs/native.log"

export CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner
export CHROMEDRIVER=/usr/bin/chromedriver
suite wasm bash -c 'cd web && cargo test --target wasm32-unknown-unknown -p gyroarray-web --color never'
count_cargo "$logs/wasm.log"

suite build make --no-print-directory wasm
suite build-test make --no-print-directory wasm-test
suite e2e node --test --test-reporter=spec --test-timeout=300000 tests/e2e/
p=$(grep -E '^ℹ pass [0-9]+' "$logs/e2e.log" | awk '{print $3}')
f=$(grep -E '^ℹ fail [0-9]+' "$logs/e2e.log" | awk '{print $3}')
passed=$((passed + ${p:-0})); failed=$((failed + ${f:-0}))

echo
echo "wall time per suite: $(IFS=,; echo "${times[*]}" | sed 's/,/, /g')"
[ ${#broken[@]} -eq 0 ] || echo "suites that did not finish cleanly: ${broken[*]}"
echo "$passed passed, $failed failed"
[ ${#broken[@]} -eq 0 ] && [ "$failed" -eq 0 ]

# gyroarray: `make serve` and `make test` install what they need on a fresh machine.
SHELL := /bin/bash
PORT ?= 8000
WASM_BINDGEN_VERSION := $(shell sed -n 's/^wasm-bindgen = "=\(.*\)"/\1/p' Cargo.toml)
WASM := target/wasm32-unknown-unknown/release/gyroarray_web.wasm
export PATH := $(HOME)/.cargo/bin:$(PATH)

.PHONY: serve test test-exports deps-py-exports wasm dist wasm-test bench-wasm deps deps-browser deps-node deps-wasm-opt clean bench bench-big fuzz lighthouse

## Build the wasm and serve www/ on http://127.0.0.1:$(PORT)
serve: wasm
	@echo "Serving http://127.0.0.1:$(PORT)/ (Ctrl-C stops)"
	python3 -m http.server $(PORT) --bind 127.0.0.1 --directory www

## Everything: native tests, wasm tests in Chromium, browser e2e; ends with "N passed, M failed"
## (the three installs run side by side: a compile, a download and unpacking, a download)
test:
	@$(MAKE) --no-print-directory -j4 deps deps-browser deps-node deps-py-exports
	bash tests/run-all.sh

## The files `gyroarray export` writes, loaded as their tools load them and checked
## (tests/exports/check_exports.py, with tests/exports/requirements.txt in target/py-exports/).
deps-py-exports:
	@target/py-exports/bin/python -c 'import cv2, numpy, yaml' 2>/dev/null || { \
		{ [ -x target/py-exports/bin/python ] || python3 -m venv target/py-exports; } && \
		target/py-exports/bin/python -m pip install -q -r tests/exports/requirements.txt; }

test-exports: deps-py-exports
	cargo build -p gyroarray-cli
	target/py-exports/bin/python tests/exports/check_exports.py target/debug/gyroarray

deps:
	@rustup target list --installed | grep -qx wasm32-unknown-unknown || rustup target add wasm32-unknown-unknown
	@wasm-bindgen --version 2>/dev/null | grep -qF "$(WASM_BINDGEN_VERSION)" || \
		cargo install wasm-bindgen-cli --version "$(WASM_BINDGEN_VERSION)"

deps-browser:
	@if ! command -v chromium >/dev/null || ! command -v chromedriver >/dev/null; then \
		apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y chromium chromium-driver; fi

deps-node:
	@[ -d tests/e2e/node_modules/playwright-core ] && [ -d tests/e2e/node_modules/axe-core ] || (cd tests/e2e && npm ci --no-audit --no-fund)

## wasm-opt from npm's binaryen (Debian's is broken), project-local in target/binaryen/, run on
## each module wasm-bindgen writes. It is told the wasm features rustc's wasm32 target emits by
## default, and simd128 (.cargo/config.toml). -O1, not -Oz or -O3: on rustc's LTO'd opt-level-3
## output -Oz and -O3 shrink the raw module but make its gzip and brotli copies larger; -O1
## makes all three smaller, with no speed difference measured (BENCHMARKS.md, "The page").
BINARYEN_VERSION := 132.0.0
WASM_OPT := target/binaryen/node_modules/.bin/wasm-opt
WASM_OPT_LEVEL ?= -O1
WASM_OPT_FLAGS := $(WASM_OPT_LEVEL) --enable-simd --enable-bulk-memory --enable-nontrapping-float-to-int \
	--enable-sign-ext --enable-reference-types --enable-multivalue --enable-mutable-globals
deps-wasm-opt:
	@$(WASM_OPT) --version 2>/dev/null | grep -qF "version $(firstword $(subst ., ,$(BINARYEN_VERSION)))" || \
		npm install --prefix target/binaryen --no-audit --no-fund --save-exact binaryen@$(BINARYEN_VERSION)

## The page's modules, www/pkg/: gyroarray_web, what the first view needs (built without the
## log readers, feature `logs`), and gyroarray_web_logs, the whole crate, which the worker loads
## when it first reads a log (BENCHMARKS.md, "Modules"). Without the name section (function
## names for stack traces, 31 KB gzipped, see BENCHMARKS.md): panics still reach the page with
## their message. Both builds link to $(WASM) (switching relinks: 1–3 min here); each is kept in
## $(SPLIT)/ and replaced only when its bytes change, so wasm-bindgen and wasm-opt (about 40 s)
## run again only for a module that changed, or when this file did.
SPLIT := target/split
keep = @mkdir -p $(dir $(SPLIT)/$(1)); cmp -s $(WASM) $(SPLIT)/$(1).wasm || cp $(WASM) $(SPLIT)/$(1).wasm
wasm: deps deps-wasm-opt
	cargo build --release --target wasm32-unknown-unknown -p gyroarray-web --no-default-features
	$(call keep,gyroarray_web)
	cargo build --release --target wasm32-unknown-unknown -p gyroarray-web
	$(call keep,gyroarray_web_logs)
	@$(MAKE) --no-print-directory www/pkg/gyroarray_web_bg.wasm www/pkg/gyroarray_web_logs_bg.wasm

www/pkg/%_bg.wasm: $(SPLIT)/%.wasm Makefile
	wasm-bindgen --target web --no-typescript --remove-name-section --out-dir www/pkg $<
	$(WASM_OPT) $(WASM_OPT_FLAGS) $@ -o $@ || { rm -f $@; exit 1; }

## The page as a static site in dist/, for any host and any sub-path: what index.html loads,
## content-hashed names (all but index.html and the service worker sw.js), .gz and .br copies. See web/dist.mjs.
dist: wasm
	node web/dist.mjs www dist

## The first view's module with the exports only the browser tests call (feature test-exports),
## in target/e2e-pkg/ beside a copy of www/pkg/'s log readers' module (`make wasm` first, as
## `make test` does; built here if missing); tests/e2e/harness.mjs serves it as pkg/ to the
## tests that need them.
wasm-test: deps deps-wasm-opt
	@[ -f www/pkg/gyroarray_web_logs_bg.wasm ] || $(MAKE) --no-print-directory wasm
	cargo build --release --target wasm32-unknown-unknown -p gyroarray-web --no-default-features --features test-exports
	$(call keep,e2e/gyroarray_web)
	@$(MAKE) --no-print-directory target/e2e-pkg/gyroarray_web_bg.wasm
	cp -p www/pkg/gyroarray_web_logs.js www/pkg/gyroarray_web_logs_bg.wasm target/e2e-pkg/

target/e2e-pkg/gyroarray_web_bg.wasm: $(SPLIT)/e2e/gyroarray_web.wasm Makefile
	wasm-bindgen --target web --no-typescript --remove-name-section --out-dir target/e2e-pkg $<
	$(WASM_OPT) $(WASM_OPT_FLAGS) $@ -o $@ || { rm -f $@; exit 1; }

## The bench page's module (tests/bench/web, the operations of tests/bench/harness), in
## www/bench-pkg/, which www/bench.html loads. Not part of the page's module.
bench-wasm: deps deps-wasm-opt
	cargo build --release --target wasm32-unknown-unknown -p gyroarray-bench-web
	wasm-bindgen --target web --no-typescript --out-dir www/bench-pkg \
		target/wasm32-unknown-unknown/release/gyroarray_bench_web.wasm
	$(WASM_OPT) $(WASM_OPT_FLAGS) www/bench-pkg/gyroarray_bench_web_bg.wasm -o www/bench-pkg/gyroarray_bench_web_bg.wasm

clean:
	cargo clean
	rm -rf www/pkg www/bench-pkg dist tests/e2e/artifacts

## Fuzz each target for FUZZ_SECONDS (nightly + cargo-fuzz). New inputs go to tests/fuzz/corpus-new/;
## a crash stops that target, is saved in tests/fuzz/artifacts/<target>/ and fails the run at the end.
## Not part of `make test` (the saved corpora are replayed there by tests/fuzz_replay.rs).
FUZZ_SECONDS ?= 60
FUZZ_TARGETS := fuzz_csv fuzz_npy fuzz_config fuzz_allan fuzz_mcap fuzz_db3 fuzz_rosbag fuzz_ulog
fuzz:
	@rustup toolchain list | grep -q '^nightly' || rustup toolchain install nightly --profile minimal
	@command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz
	@failed=; for t in $(FUZZ_TARGETS); do \
		echo "=== $$t: $(FUZZ_SECONDS) s"; \
		mkdir -p tests/fuzz/corpus-new/$$t tests/fuzz/corpus/$$t; \
		dict=; [ -f tests/fuzz/dict/$$t.dict ] && dict=-dict=tests/fuzz/dict/$$t.dict; \
		cargo +nightly fuzz run --fuzz-dir tests/fuzz $$t tests/fuzz/corpus-new/$$t tests/fuzz/corpus/$$t -- \
			-max_total_time=$(FUZZ_SECONDS) -timeout=10 -print_final_stats=1 $$dict || failed="$$failed $$t"; \
	done; \
	if [ -n "$$failed" ]; then echo "fuzz: crashes in$$failed (see tests/fuzz/artifacts/)"; exit 1; fi

## Benchmarks, not part of `make test` (about 13 min): native `gyroarray-bench` (tests/bench/native), the same
## operations in wasm in headless Chromium beside native (and the page's own timings),
## allantools/scipy on the same data, and `gyroarray allan` against allantools as whole processes
## (tests/bench/allan_process.py, on compare.py's 10⁷-sample file). Tables on stdout, JSON in
## target/bench/; see BENCHMARKS.md.
BENCH_SIZES ?= 1e5,1e6,1e7
BENCH_REPEAT ?= 5
BENCH_COMPARE_SIZES ?= 1e6,1e7
bench: wasm bench-wasm deps-browser deps-node
	cargo build --release -p gyroarray-bench-native -p gyroarray-cli
	@mkdir -p target/bench
	target/release/gyroarray-bench --sizes $(BENCH_SIZES) --repeat $(BENCH_REPEAT) --save target/bench/native.json
	node tests/bench/wasm.mjs --sizes $(BENCH_SIZES) --repeat $(BENCH_REPEAT) --native target/bench/native.json --out target/bench/wasm.json
	python3 tests/bench/compare.py --sizes $(BENCH_COMPARE_SIZES) --repeat $(BENCH_REPEAT) --out target/bench/compare.json
	python3 tests/bench/allan_process.py --repeat $(BENCH_REPEAT)
	python3 tests/bench/big_files.py
	node tests/bench/big_page.mjs --euroc-duration 28800 --repeat 3

## Hours-long logs (BENCHMARKS.md, "Hours-long logs"): `gyroarray analyse` on an 8 h EuRoC CSV
## and 3 h ROS 1 / ROS 2 bags beside pandas / rosbags + allantools (rosbags takes 5-10 min a
## bag); writes one file of up to 1.6 GB at a time under target/tmp, deleted after its runs.
bench-big:
	cargo build --release -p gyroarray-cli
	python3 tests/bench/big_files.py

## Lighthouse 12.2.3 (tests/bench/lighthouse/, installed there from its package-lock) in its
## default mobile mode (simulated Slow 4G, 4× CPU slowdown) against `make dist`'s site, served
## with its .br/.gz copies by tests/bench/lighthouse/serve.mjs. Prints the four scores, LCP,
## TBT and CLS; reports in target/lighthouse/. A benchmark, not part of `make test`.
lighthouse: dist deps-browser
	@[ -x tests/bench/lighthouse/node_modules/.bin/lighthouse ] || (cd tests/bench/lighthouse && npm ci --no-audit --no-fund)
	CHROME_PATH=/usr/bin/chromium node tests/bench/lighthouse/run.mjs dist target/lighthouse/report

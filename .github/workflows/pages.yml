# Publishes the page to GitHub Pages: `make dist` builds dist/ (see web/dist.mjs), which is
# uploaded as the Pages artifact and deployed. Turn it on in Settings → Pages → Source:
# GitHub Actions.
name: Pages

on:
  push:
    branches: [main]
  workflow_dispatch:

permissions:
  contents: read
  pages: write
  id-token: write

# One deployment at a time; a newer push waits rather than cancelling one in progress.
concurrency:
  group: pages
  cancel-in-progress: false

jobs:
  build:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v5
      - uses: actions/configure-pages@v6
      # wasm-bindgen-cli takes minutes to compile: kept between runs while Cargo.toml (its pin) is unchanged.
      - uses: actions/cache@v4
        with:
          path: |
            ~/.cargo/bin/wasm-bindgen
            ~/.cargo/bin/wasm-bindgen-test-runner
            ~/.cargo/bin/wasm2es6js
          key: wasm-bindgen-cli-${{ runner.os }}-${{ hashFiles('Cargo.toml') }}
      # The runner has rustup and Node; `make deps` adds the wasm32 target and installs
      # wasm-bindgen-cli at the version Cargo.toml pins, as on a developer's machine.
      - name: Rust toolchain, wasm32 target and wasm-bindgen-cli
        run: |
          rustup toolchain install stable --profile minimal
          make deps
      - name: Build dist/
        run: make dist
      - uses: actions/upload-pages-artifact@v5
        with:
          path: dist

  deploy:
    needs: build
    runs-on: ubuntu-latest
    environment:
      name: github-pages
      url: ${{ steps.deployment.outputs.page_url }}
    steps:
      - id: deployment
        uses: actions/deploy-pages@v5

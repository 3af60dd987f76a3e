# Builds the web app and publishes dist/ on GitHub Pages (https://<owner>.github.io/<repo>/).
# Repository settings → Pages → Source: "GitHub Actions". It only builds and deploys: the tests
# run elsewhere (scripts/check.sh) and do not depend on this workflow.
name: Pages

on:
  push:
    branches: [main]
  workflow_dispatch:

permissions:
  contents: read
  pages: write
  id-token: write

# One deployment at a time; a newer push waits instead of cancelling one half-deployed.
concurrency:
  group: pages
  cancel-in-progress: false

jobs:
  build:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4

      # trunk and wasm-bindgen-cli, built by scripts/install-tools.sh (it skips what is there at
      # the right version, so an older cache is still useful).
      - name: Cache the cargo-installed tools
        uses: actions/cache@v4
        with:
          path: |
            ~/.cargo/bin/trunk
            ~/.cargo/bin/wasm-bindgen
            ~/.cargo/bin/wasm-bindgen-test-runner
            ~/.cargo/bin/wasm2es6js
            ~/.cargo/.crates.toml
            ~/.cargo/.crates2.json
          key: tools-${{ runner.os }}-${{ hashFiles('scripts/install-tools.sh', 'Cargo.lock') }}
          restore-keys: tools-${{ runner.os }}-

      - name: Cache the crates and the build
        uses: actions/cache@v4
        with:
          path: |
            ~/.cargo/registry/index
            ~/.cargo/registry/cache
            ~/.cargo/git/db
            target
          key: build-${{ runner.os }}-${{ hashFiles('rust-toolchain.toml', 'Cargo.lock') }}
          restore-keys: build-${{ runner.os }}-

      # The toolchain of rust-toolchain.toml with its wasm32 target, trunk, wasm-bindgen-cli at
      # the Cargo.lock version, wasm-opt (binaryen 132 from npm); no browser.
      - name: Install the tools
        run: bash scripts/install-tools.sh --no-browser

      # Trunk.toml builds offline (cargo --offline), so the crates are fetched first.
      - name: Fetch the crates
        run: cargo fetch --locked

      # Same command as scripts/check.sh; scripts/env.sh puts node_modules/.bin (wasm-opt) on PATH.
      - name: Build dist/
        run: |
          source scripts/env.sh
          trunk build --release --offline --skip-version-check
          ls -l dist

      - uses: actions/configure-pages@v5

      - uses: actions/upload-pages-artifact@v4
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
        uses: actions/deploy-pages@v4

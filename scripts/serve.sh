#!/usr/bin/env bash
# Builds the web app and serves it on http://127.0.0.1:8080 (rebuilding on changes), after
# installing what the build needs when it is missing (wasm32 target, trunk, wasm-bindgen-cli,
# wasm-opt from npm). Offline: trunk downloads nothing.
#
#   bash scripts/serve.sh            # port 8080
#   PORT=9000 bash scripts/serve.sh
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$H4_REPO"
bash scripts/install-tools.sh --no-browser
exec trunk serve --release --offline --skip-version-check --address 127.0.0.1 --port "${PORT:-8080}"

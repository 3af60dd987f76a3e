# shellcheck shell=bash
# Sourced by the other scripts: the paths where the tools they install live.
#   source scripts/env.sh
# - cargo-installed tools (trunk, wasm-bindgen) in $CARGO_HOME/bin;
# - npm tools (wasm-opt from binaryen@132) in node_modules/.bin, so trunk finds the wasm-opt
#   whose version matches `wasm_opt = "version_132"` in Trunk.toml instead of downloading one.
H4_REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export H4_REPO
case ":$PATH:" in
  *":${CARGO_HOME:-$HOME/.cargo}/bin:"*) ;;
  *) PATH="${CARGO_HOME:-$HOME/.cargo}/bin:$PATH" ;;
esac
case ":$PATH:" in
  *":$H4_REPO/node_modules/.bin:"*) ;;
  *) PATH="$H4_REPO/node_modules/.bin:$PATH" ;;
esac
export PATH

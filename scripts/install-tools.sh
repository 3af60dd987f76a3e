#!/usr/bin/env bash
# Installs what building and testing h4-sim needs, and only what is missing, so a second run
# takes a few seconds and installs nothing. Versions: shared/design/toolchain.md.
#
#   bash scripts/install-tools.sh               # everything
#   bash scripts/install-tools.sh --no-browser  # skip Debian's chromium (enough to build and serve)
#
# - rustup: the toolchain pinned in rust-toolchain.toml, its wasm32-unknown-unknown target,
#   rustfmt and clippy;
# - cargo install: trunk 0.21.14 (--locked), wasm-bindgen-cli at the version of the
#   wasm-bindgen crate in Cargo.lock (without --locked: one of its locked dependencies is
#   missing from the registry);
# - apt: chromium (/usr/bin/chromium), for the browser test;
# - npm (package.json / package-lock.json): playwright-core and binaryen@132.0.0 (wasm-opt;
#   Debian's binaryen builds a module that fails in the browser).
# Nothing here downloads from outside the package registries: trunk then builds offline.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$H4_REPO"

TRUNK_VERSION=0.21.14
want_chromium=1
for arg in "$@"; do
  case "$arg" in
    --no-browser) want_chromium=0 ;;
    *) echo "install-tools: unknown option '$arg' (options: --no-browser)" >&2; exit 2 ;;
  esac
done
log() { echo "install-tools: $*"; }
die() { echo "install-tools: ERROR: $*" >&2; exit 1; }
as_root() { if [ "$(id -u)" = 0 ]; then "$@"; else sudo "$@"; fi; }
installed=()

command -v rustup >/dev/null || die "rustup not found (the machine's Rust toolchain comes with it)"
command -v cargo >/dev/null || die "cargo not found"

# --- the pinned toolchain (rust-toolchain.toml) -------------------------------------------
# Every cargo call in this directory needs it. When the machine's stable toolchain is that
# version, link it under the pinned name (nothing to download); otherwise install it.
PINNED="$(sed -n 's/^channel *= *"\(.*\)"/\1/p' rust-toolchain.toml)"
[ -n "$PINNED" ] || die "no channel in rust-toolchain.toml"
if ! rustup toolchain list | grep -q "^$PINNED-"; then
  stable="$(cd / && rustc +stable --version 2>/dev/null | cut -d' ' -f2 || true)"
  if [ "$stable" = "$PINNED" ]; then
    log "linking the stable toolchain ($stable) as $PINNED"
    rustup toolchain link "$PINNED" "$(cd / && rustc +stable --print sysroot)"
  else
    log "installing toolchain $PINNED (stable here is ${stable:-missing})"
    rustup toolchain install "$PINNED" --profile minimal -c rustfmt -c clippy -t wasm32-unknown-unknown
  fi
  installed+=("toolchain $PINNED")
fi

# --- rustup target and components --------------------------------------------------------
# (Lists are read into variables first: `rustup … | grep -q` can fail under pipefail when grep
# exits early.)
targets="$(rustup target list --installed)"
components="$(rustup component list --installed)"
if ! grep -qx wasm32-unknown-unknown <<<"$targets"; then
  log "installing rust target wasm32-unknown-unknown"
  rustup target add wasm32-unknown-unknown
  installed+=("wasm32-unknown-unknown")
fi
for comp in rustfmt clippy; do
  if ! grep -q "^$comp" <<<"$components"; then
    log "installing rustup component $comp"
    rustup component add "$comp"
    installed+=("$comp")
  fi
done

# --- how the two cargo-installed tools are built --------------------------------------------
# They are built once per machine and then run for seconds per build, so they are built for a
# short build rather than for speed: opt-level 0, no LTO, 16 codegen units, no debug info
# (trunk's own release profile asks for fat LTO and one codegen unit). Both build into one
# target dir, so what they share is built once; it is removed afterwards. Against opt-level 1
# this takes 226 s instead of 465 and costs the web build about 2 s (wasm-bindgen's run on the
# app, same output): BENCHMARKS.md.
tools_target=""
tool_install() {
  if [ -z "$tools_target" ]; then
    tools_target="$(mktemp -d "${TMPDIR:-/tmp}/h4-tools-build.XXXXXX")"
    trap 'rm -rf "$tools_target"' EXIT
  fi
  CARGO_TARGET_DIR="$tools_target" \
    CARGO_PROFILE_RELEASE_OPT_LEVEL=0 \
    CARGO_PROFILE_RELEASE_LTO=false \
    CARGO_PROFILE_RELEASE_CODEGEN_UNITS=16 \
    CARGO_PROFILE_RELEASE_DEBUG=false \
    cargo install "$@"
}

# --- trunk --------------------------------------------------------------------------------
have_trunk="$(trunk --version 2>/dev/null || true)"
if [ "$have_trunk" != "trunk $TRUNK_VERSION" ]; then
  log "installing trunk $TRUNK_VERSION (found: ${have_trunk:-none}); takes several minutes"
  tool_install --locked trunk --version "$TRUNK_VERSION"
  installed+=("trunk $TRUNK_VERSION")
fi

# --- wasm-bindgen-cli, same version as the wasm-bindgen crate in Cargo.lock ---------------
WB_VERSION="$(awk '$0 == "name = \"wasm-bindgen\"" { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)"
[ -n "$WB_VERSION" ] || die "no wasm-bindgen package in Cargo.lock"
have_wb="$(wasm-bindgen --version 2>/dev/null || true)"
if [ "$have_wb" != "wasm-bindgen $WB_VERSION" ]; then
  log "installing wasm-bindgen-cli $WB_VERSION (found: ${have_wb:-none}); takes a few minutes"
  tool_install wasm-bindgen-cli --version "$WB_VERSION"
  installed+=("wasm-bindgen-cli $WB_VERSION")
fi

# --- chromium (and node/npm if ever missing) from Debian ------------------------------------
need_chromium=0
[ "$want_chromium" = 1 ] && [ ! -x /usr/bin/chromium ] && need_chromium=1
if [ "$need_chromium" = 1 ] || ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  pkgs=()
  [ "$need_chromium" = 1 ] && pkgs+=(chromium)
  command -v node >/dev/null || pkgs+=(nodejs)
  command -v npm >/dev/null || pkgs+=(npm)
  log "installing Debian packages: ${pkgs[*]}"
  as_root apt-get update -q
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -q "${pkgs[@]}" </dev/null
  installed+=("${pkgs[@]}")
fi

# --- npm packages (playwright-core, binaryen) ---------------------------------------------
# node_modules/.h4-stamp holds the checksum of package.json + package-lock.json it was
# installed from; reinstall when they change or node_modules is gone.
stamp="node_modules/.h4-stamp"
want="$(cat package.json package-lock.json | sha256sum | cut -d' ' -f1)"
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ]; then
  log "installing npm packages (npm ci)"
  npm ci --no-audit --no-fund </dev/null
  echo "$want" >"$stamp"
  installed+=("npm packages")
fi

# --- verify -------------------------------------------------------------------------------
wasm_opt="$(wasm-opt --version 2>/dev/null || true)"
case "$wasm_opt" in
  *"(version_132)"*) ;;
  *) die "wasm-opt on PATH is '${wasm_opt:-missing}' ($(command -v wasm-opt || echo none)), want version_132 from node_modules/.bin" ;;
esac
[ "$(trunk --version)" = "trunk $TRUNK_VERSION" ] || die "trunk is not $TRUNK_VERSION"
[ "$(wasm-bindgen --version)" = "wasm-bindgen $WB_VERSION" ] || die "wasm-bindgen is not $WB_VERSION"
node -e "import('playwright-core').catch(() => process.exit(1))" || die "playwright-core is not installed"

browser="$(/usr/bin/chromium --version 2>/dev/null | grep -i chromium || echo 'no chromium')"
log "trunk $TRUNK_VERSION, wasm-bindgen $WB_VERSION, $wasm_opt, $browser, node $(node --version)"
if [ ${#installed[@]} -eq 0 ]; then
  log "everything was already installed"
else
  log "installed: ${installed[*]}"
fi

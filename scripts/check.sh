#!/usr/bin/env bash
# The one command that checks everything CI checks, on a fresh machine or an old one:
#
#   bash scripts/check.sh            # all steps
#   bash scripts/check.sh fmt clippy # only the named steps (after installing the tools)
#
# Steps: tools (scripts/install-tools.sh), fmt, clippy (native, all targets), clippy-wasm
# (h4-core and the app for wasm32), test, doc, web (trunk build into dist/), e2e (headless
# Chromium on dist/: the app, then offline use under a subpath). It stops at the first failing
# step, names it, and prints the time of each step. All cargo steps share one target dir
# (target/, or $CARGO_TARGET_DIR).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$H4_REPO"

ALL_STEPS=(tools fmt clippy clippy-wasm test doc web e2e)
if [ $# -gt 0 ]; then
  for s in "$@"; do
    [[ " ${ALL_STEPS[*]} " == *" $s "* ]] || { echo "check.sh: unknown step '$s' (steps: ${ALL_STEPS[*]})" >&2; exit 2; }
  done
  STEPS=(tools "$@")
else
  STEPS=("${ALL_STEPS[@]}")
fi

timings=()
t_all=$(date +%s)
# Output of the test steps, to add up their counts into the closing `N passed, N failed` line.
results_log="$(mktemp)"
trap 'rm -f "$results_log"' EXIT
summary() {
  echo
  echo "check.sh: step timings"
  for t in "${timings[@]}"; do echo "  $t"; done
  echo "  total: $(( $(date +%s) - t_all )) s"
}

step_cmd() {
  case "$1" in
    tools) bash scripts/install-tools.sh ;;
    fmt) cargo fmt --all -- --check ;;
    clippy) cargo clippy --workspace --all-targets -- -D warnings ;;
    # lib and bin targets only: the dev-dependencies (egui_kittest) are native-only.
    clippy-wasm) cargo clippy -p h4-core -p h4-sim --target wasm32-unknown-unknown -- -D warnings ;;
    test) cargo test --workspace 2>&1 | tee -a "$results_log" ;;
    doc) RUSTDOCFLAGS="${RUSTDOCFLAGS:-} -Dwarnings" cargo doc --workspace --no-deps ;;
    # Release and offline per Trunk.toml; said again here so a Trunk.toml change cannot make
    # CI download a tool.
    web) trunk build --release --offline --skip-version-check ;;
    # The app in the browser, then offline use and updates under a subpath (service worker).
    e2e) node tests/e2e/app.spec.mjs 2>&1 | tee -a "$results_log" \
      && node tests/e2e/offline.mjs 2>&1 | tee -a "$results_log" ;;
  esac
}

for s in "${STEPS[@]}"; do
  echo
  echo "==> check.sh: $s"
  t0=$(date +%s)
  rc=0
  step_cmd "$s" </dev/null || rc=$?
  dt=$(( $(date +%s) - t0 ))
  if [ "$rc" -ne 0 ]; then
    timings+=("$s: FAILED (exit $rc) after $dt s")
    summary
    echo
    echo "check.sh: FAILED at step '$s' (exit $rc)" >&2
    exit "$rc"
  fi
  timings+=("$s: $dt s")
done
summary
echo "check.sh: all steps passed (${STEPS[*]})"
# cargo test: "test result: ok. 12 passed; 0 failed; 1 ignored; ..." per test binary;
# e2e: "6 passed, 0 failed, 0 skipped".
awk '
  /^test result:/ { for (i = 1; i <= NF; i++) { if ($(i+1) ~ /^passed/) p += $i; if ($(i+1) ~ /^failed/) f += $i; if ($(i+1) ~ /^ignored/) k += $i } }
  /^[0-9]+ passed, [0-9]+ failed/ { p += $1; f += $3; if ($5 != "") k += $5 }
  END { if (p + f + k > 0) printf "%d passed, %d failed, %d skipped\n", p, f, k }
' "$results_log"

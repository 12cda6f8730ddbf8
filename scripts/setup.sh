#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine: installs the Debian packages hoi needs
# (idempotent), configures and builds, then does what the first argument asks:
#   demo   (default) generate a movebox sequence, run the physics (bl and full) and open the
#          workbench on it; without a display, print the CLI report and Tables 1-2 instead
#   test   run the whole test suite (GUI tests under Xvfb)
#   sanitize  build the core and CLI tests with AddressSanitizer + UBSan and run them
#   fuzz   build the readers' libFuzzer harnesses with clang-14 (ASan + UBSan) and run each on
#          HOI_FUZZ_RUNS (30000) inputs from a fixed seed, at most HOI_FUZZ_SECONDS (60) (ctest -L fuzz);
#          a campaign: HOI_FUZZ_RUNS=-1 HOI_FUZZ_SECONDS=600
#   build  only install and build
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
ACTION="${1:-demo}"
BUILD_DIR="${HOI_BUILD_DIR:-$ROOT/build}"
JOBS="${HOI_JOBS:-$(nproc)}"

log() { printf '\033[1m[setup]\033[0m %s\n' "$*" >&2; }

install_packages() {
  mapfile -t wanted < <(grep -v '^\s*#' "$ROOT/scripts/packages.txt" | sed '/^\s*$/d')
  local missing=()
  for pkg in "${wanted[@]}"; do
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    log "all ${#wanted[@]} Debian packages present"
    return
  fi
  log "installing ${#missing[@]} Debian packages: ${missing[*]}"
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "error: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
    sudo="sudo"
  fi
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
}

configure_and_build() {
  local dir="$1"; shift
  cmake -S "$ROOT" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" >/dev/null
  log "building in $dir with $JOBS jobs"
  cmake --build "$dir" -j "$JOBS"
}

run_with_display() {
  if [ -n "${DISPLAY:-}" ] && [ "${CI:-}" != "true" ]; then "$@"; else xvfb-run -a -s "-screen 0 1280x1024x24" "$@"; fi
}

install_packages
case "$ACTION" in
  build)
    configure_and_build "$BUILD_DIR"
    ;;
  demo)
    configure_and_build "$BUILD_DIR"
    # The main job on a generated sequence: movebox at the paper's length (a hand lifts and carries a
    # box), the depth tracker and the physics in the baseline and full modes, then the workbench on
    # it (or the report).
    DEMO="$BUILD_DIR/demo-movebox"
    HOI="$BUILD_DIR/bin/hoi"
    if [ ! -f "$DEMO/sequence.json" ]; then
      log "generating $DEMO (480 frames of movebox with ground truth)"
      "$HOI" synth --scenario movebox --out "$DEMO" --overwrite
    fi
    for mode in bl full; do "$HOI" run "$DEMO" --mode "$mode" --out "$DEMO/results-$mode.json"; done
    if [ -n "${DISPLAY:-}" ]; then
      log "opening the workbench on $DEMO"
      exec "$BUILD_DIR/bin/hoi-workbench" "$DEMO" --results "$DEMO/results-bl.json" --results "$DEMO/results-full.json" \
        --frame 260 --focus-hand --panels evaluation,inspector
    else
      log "no display: the CLI report of $DEMO (run with a display to open the workbench)"
      "$HOI" info "$DEMO"
      "$HOI" eval --sequence "$DEMO" --results "$DEMO/results-bl.json" "$DEMO/results-full.json"
    fi
    ;;
  test)
    configure_and_build "$BUILD_DIR"
    cd "$BUILD_DIR"
    # GUI tests wrap themselves in xvfb-run; the rest need no display.
    ctest --output-on-failure --timeout 600 -j "$JOBS"
    ;;
  sanitize)
    SAN_DIR="${HOI_SANITIZE_BUILD_DIR:-$ROOT/build-sanitize}"
    configure_and_build "$SAN_DIR" -DHOI_SANITIZE=ON -DHOI_BUILD_GUI=OFF -DHOI_BUILD_BENCHMARKS=OFF
    cd "$SAN_DIR"
    # OpenNI2 keeps driver state past shutdown; leaks inside it are not ours.
    export LSAN_OPTIONS="suppressions=$ROOT/tests/lsan.supp:print_suppressions=0"
    export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
    ctest --output-on-failure --timeout 600 -j "$JOBS" -L "core|cli"
    ;;
  fuzz)
    FUZZ_DIR="${HOI_FUZZ_BUILD_DIR:-$ROOT/build-fuzz}"
    CC=clang-14 CXX=clang++-14 cmake -S "$ROOT" -B "$FUZZ_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DHOI_FUZZ=ON -DHOI_BUILD_GUI=OFF -DHOI_BUILD_BENCHMARKS=OFF -DHOI_FUZZ_RUNS="${HOI_FUZZ_RUNS:-30000}" -DHOI_FUZZ_SECONDS="${HOI_FUZZ_SECONDS:-60}" >/dev/null
    log "building the fuzz harnesses in $FUZZ_DIR with $JOBS jobs"
    cmake --build "$FUZZ_DIR" -j "$JOBS" --target fuzz_all
    cd "$FUZZ_DIR"
    export LSAN_OPTIONS="suppressions=$ROOT/tests/lsan.supp:print_suppressions=0"
    export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
    ctest --output-on-failure -j "$JOBS" -L fuzz
    ;;
  *)
    echo "usage: scripts/setup.sh [demo|test|sanitize|fuzz|build]" >&2
    exit 2
    ;;
esac

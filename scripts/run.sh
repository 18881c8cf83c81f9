#!/usr/bin/env bash
# The one entry point: `bash scripts/run.sh main` or `bash scripts/run.sh test`, from any folder.
#
# Sets up a fresh Debian 12 machine that has only python3 (as root): python3-venv if `python3 -m venv`
# cannot make a venv, the Debian libraries for off-screen MuJoCo rendering (EGL), a C compiler and Python's
# headers (for the compiled kernel storm_core.analysis._kernel), a venv in .venv with a NON-editable
# `pip install ".[test]"` of this repo, then runs the job:
#   main  the main job (the command in MAIN_CMD below)
#   test  ruff, mypy (strict on storm_core) and pytest, run from a temporary folder so that the tests
#         import the installed packages, not the source tree; then the tests marked `numerics` again
#         under another OpenBLAS kernel the CPU supports (OPENBLAS_CORETYPE, scripts/blas_kernel.py)
set -euo pipefail

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="$REPO/.venv"
PYTHON="${PYTHON:-python3}"
MAIN_CMD=(storm demo --out "$REPO/demo-output")   # The main job: the demo page, demo-output/index.html.
RENDER_DEBS=(libegl1 libegl-mesa0 libgl1-mesa-dri libopengl0)

log() { printf '[run.sh] %s\n' "$*" >&2; }
die() { printf '[run.sh] error: %s\n' "$*" >&2; exit 1; }

usage() {
  cat >&2 <<USAGE
usage: bash scripts/run.sh {main|test}
  main  set up and run the main job (${MAIN_CMD[*]})
  test  set up and run the checks: ruff, mypy, pytest
USAGE
}

APT_UPDATED=0
apt_install() {
  # apt_install PKG...: install Debian packages as root; return 1 if that cannot be done here.
  if ! command -v apt-get >/dev/null 2>&1; then
    log "apt-get not found (not Debian?); please install by hand: $*"
    return 1
  fi
  if [[ "$(id -u)" -ne 0 ]]; then
    log "not root, so cannot install Debian packages; please run: sudo apt-get install -y $*"
    return 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  if [[ "$APT_UPDATED" -eq 0 ]]; then
    log "apt-get update"
    apt-get update -qq
    APT_UPDATED=1
  fi
  log "apt-get install $*"
  if ! apt-get install -y -qq --no-install-recommends "$@" >/dev/null; then
    # "Unmet dependencies": packages removed with their dependents left behind (or a mirror ahead of the
    # installed ones). apt's repair with no package named resolves them; then try once more.
    log "apt-get install -f (repairing unmet dependencies), then apt-get install $* again"
    apt-get install -y -qq -f --no-install-recommends >/dev/null || return 1
    apt-get install -y -qq --no-install-recommends "$@" >/dev/null
  fi
}

deb_installed() {
  dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q 'install ok installed'
}

ensure_render_libs() {
  if ! command -v dpkg-query >/dev/null 2>&1; then
    log "dpkg-query not found; skipping the check for off-screen rendering libraries (${RENDER_DEBS[*]})"
    return 0
  fi
  local missing=() deb
  for deb in "${RENDER_DEBS[@]}"; do
    deb_installed "$deb" || missing+=("$deb")
  done
  if [[ ${#missing[@]} -gt 0 ]]; then
    apt_install "${missing[@]}" || log "continuing without ${missing[*]}: off-screen rendering may fail"
  fi
}

ensure_build_tools() {
  # The compiled kernel (storm_core.analysis._kernel, setup.py) needs a C compiler and the headers of the venv's
  # Python. Without them the install still succeeds (the extension is optional) but a test fails.
  local include deb debs=()
  command -v cc >/dev/null 2>&1 || debs+=(gcc libc6-dev)
  include="$("$VENV/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["include"])')"
  if [[ ! -f "$include/Python.h" ]]; then
    # Debian's python3: its headers are python3.X-dev (python3-dev pulls the matching one).
    debs+=(python3-dev)
  fi
  if [[ ${#debs[@]} -gt 0 ]] && ! apt_install "${debs[@]}"; then
    # libc6-dev must match the installed libc6 exactly; a mirror ahead of the image may only resolve
    # with that version named
    local libc pinned=()
    libc="$(dpkg-query -W -f='${Version}' libc6 2>/dev/null || true)"
    for deb in "${debs[@]}"; do
      if [[ "$deb" == libc6-dev && -n "$libc" ]]; then pinned+=("libc6-dev=$libc"); else pinned+=("$deb"); fi
    done
    apt_install "${pinned[@]}" || log "continuing without ${debs[*]}: storm_core.analysis._kernel will not be built"
  fi
}

ensure_browser() {
  # The GUI tests (tests/test_gui*.py) drive Debian's chromium headless through Playwright (no browser
  # download: Playwright is pointed at this binary).
  command -v chromium >/dev/null 2>&1 && return 0
  apt_install chromium || log "continuing without chromium: the GUI browser tests will be skipped"
}

venv_ok() { [[ -x "$VENV/bin/python" ]] && "$VENV/bin/python" -m pip --version >/dev/null 2>&1; }

ensure_venv() {
  venv_ok && return 0
  command -v "$PYTHON" >/dev/null 2>&1 || die "$PYTHON not found"
  rm -rf "$VENV"
  log "creating $VENV"
  if ! "$PYTHON" -m venv "$VENV" >/dev/null 2>&1; then
    # Debian ships venv's pip bootstrap (ensurepip) separately, in python3-venv.
    rm -rf "$VENV"
    apt_install python3-venv || die "'$PYTHON -m venv' failed and python3-venv cannot be installed"
    "$PYTHON" -m venv "$VENV" || die "'$PYTHON -m venv $VENV' failed"
  fi
  venv_ok || die "the venv at $VENV has no working pip"
}

install_project() {
  log "installing storm-sim[test] into $VENV (non-editable)"
  "$VENV/bin/python" -m pip install -q --upgrade pip
  # A stale build/ could put deleted files into the wheel.
  rm -rf "$REPO/build" "$REPO"/*.egg-info
  # pip rebuilds and reinstalls a local folder every time, even at the same version.
  "$VENV/bin/python" -m pip install -q "$REPO[test]"
  rm -rf "$REPO/build" "$REPO"/*.egg-info
}

run_main() {
  "${MAIN_CMD[@]}"
}

finish_tests() {
  # finish_tests WORK START: on exit, pass or fail: remove the temporary folder, say how long it took.
  rm -rf "$1"
  log "tests took $((SECONDS - $2)) s"
}

run_tests() {
  local start=$SECONDS
  log "ruff check"
  (cd "$REPO" && ruff check .)
  log "mypy (strict on storm_core)"
  (cd "$REPO" && mypy storm_core storm_sim)
  log "pytest (installed packages, from a temporary folder)"
  local work
  work="$(mktemp -d)"
  # shellcheck disable=SC2064  # Expand $work and $start now.
  trap "finish_tests '$work' $start" EXIT
  local pytest=(python -m pytest -q -p no:cacheprovider -c "$REPO/pyproject.toml" --rootdir "$REPO")
  (cd "$work" && "${pytest[@]}" "$REPO/tests")
  # The numerics-sensitive tests again under another OpenBLAS kernel: last bits of floats differ
  # between kernels, and no test may depend on them (scripts/blas_kernel.py picks the kernel).
  local coretype status=0
  coretype="$(python "$REPO/scripts/blas_kernel.py" --alternative)" || status=$?
  if [[ "$status" -eq 3 ]]; then
    log "no other OpenBLAS kernel on this CPU: the numerics tests ran once"
  elif [[ "$status" -ne 0 ]]; then
    die "scripts/blas_kernel.py failed (exit $status)"
  else
    log "pytest -m numerics again, with OPENBLAS_CORETYPE=$coretype"
    (cd "$work" && OPENBLAS_CORETYPE="$coretype" "${pytest[@]}" -m numerics "$REPO/tests")
  fi
}

main() {
  if [[ $# -ne 1 ]]; then usage; exit 2; fi
  local job="$1"
  case "$job" in
    main|test) ;;
    -h|--help) usage; exit 0 ;;
    *) usage; exit 2 ;;
  esac
  local start=$SECONDS
  ensure_venv
  ensure_render_libs
  ensure_build_tools
  install_project
  log "set-up took $((SECONDS - start)) s (venv, Debian packages, pip install)"
  export MUJOCO_GL="${MUJOCO_GL:-egl}"
  export PATH="$VENV/bin:$PATH"
  case "$job" in
    main) run_main ;;
    test) ensure_browser; run_tests ;;
  esac
}

main "$@"

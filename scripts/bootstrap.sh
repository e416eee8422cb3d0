#!/usr/bin/env bash
# Shared setup of the two Quick-start commands: Debian packages (only those missing, and only as root), a
# virtual environment in .venv, the build requirements read from pyproject.toml, and the loadersim package with
# the loadersim-controller binary (in .venv/bin).
# Idempotent: a second run only rebuilds what changed (the CMake build tree is kept in build/).
#
#   LOADERSIM_DEBS="extra Debian packages" LOADERSIM_EXTRAS="[test]" source scripts/bootstrap.sh
# leaves VENV, PY and ROOT set for the caller (it does not read the caller's positional arguments).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="${LOADERSIM_VENV:-$ROOT/.venv}"
PYTHON="${PYTHON:-python3}"

log() { printf '[loadersim] %s\n' "$*" >&2; }
# pip, quiet, without the notices some machines' pip configuration prints for absent local indexes.
pip_q() { "$PY" -m pip -q --disable-pip-version-check "$@" 2>&1 | { grep -v "is ignored: it is neither a file nor a directory" || true; }; }

read -r -a debs <<<"${LOADERSIM_DEBS:-}"
# The loadersim-controller binary reads TOML with toml++ (Debian: libtomlplusplus-dev); the package install below
# builds it and puts it into the venv's bin/ (without toml++ it is skipped and the rest still builds).
debs+=(libtomlplusplus-dev)
# A venv needs ensurepip (Debian: python3-venv); the C++ extension needs Python.h (Debian: python3-dev).
if ! "$PYTHON" -c 'import ensurepip' >/dev/null 2>&1; then debs+=(python3-venv); fi
if ! "$PYTHON" -c 'import os,sysconfig,sys; sys.exit(not os.path.exists(os.path.join(sysconfig.get_paths()["include"],"Python.h")))'; then
  debs+=(python3-dev)
fi
missing=()
for p in "${debs[@]}"; do
  [[ " ${missing[*]} " == *" $p "* ]] && continue  # listed twice (the caller's LOADERSIM_DEBS and the above)
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if ((${#missing[@]})); then
  if [ "$(id -u)" -eq 0 ]; then
    log "installing Debian packages: ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq >/dev/null
    apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  else
    log "missing Debian packages: ${missing[*]}"
    log "run as root, or: sudo apt-get install ${missing[*]}"
    exit 1
  fi
fi

if [ ! -x "$VENV/bin/python" ]; then
  log "creating virtual environment $VENV"
  "$PYTHON" -m venv "$VENV"
fi
PY="$VENV/bin/python"
export PATH="$VENV/bin:$PATH"

# Build requirements come from pyproject.toml, so the list lives in one place; ninja so no make is needed.
mapfile -t buildreqs < <("$PY" -c 'import tomllib;print("\n".join(tomllib.load(open("'"$ROOT"'/pyproject.toml","rb"))["build-system"]["requires"]))')
log "installing build requirements"
pip_q install "${buildreqs[@]}" ninja
log "building and installing loadersim (C++ core + Python package)"
pip_q install --no-build-isolation "$ROOT${LOADERSIM_EXTRAS:-}"

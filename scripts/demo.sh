#!/usr/bin/env bash
# Quick start, command 1: set up (if needed) and run the main job on the embedded default configuration.
# Extra arguments go to `loadersim demo` (see `loadersim demo --help`).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/bootstrap.sh"
exec "$VENV/bin/loadersim" demo "$@"

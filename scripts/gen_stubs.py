"""Write the type stubs of the compiled core, python/harness/loadersim/_core.pyi, with pybind11-stubgen (pinned in
pyproject's [test] extras), from the installed loadersim._core. tests/python/test_bindings.py regenerates them and
fails if the checked-in file differs: run this after changing a binding, then reinstall nothing.

    .venv/bin/python scripts/gen_stubs.py            # rewrite the stubs
    .venv/bin/python scripts/gen_stubs.py --check    # exit 1 if they are stale
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

STUB = Path(__file__).resolve().parents[1] / "python" / "harness" / "loadersim" / "_core.pyi"


def generate() -> str:
    with tempfile.TemporaryDirectory() as out:
        subprocess.run(
            [sys.executable, "-m", "pybind11_stubgen", "loadersim._core", "--exit-code", "-o", out],
            check=True,
            capture_output=True,
            text=True,
        )
        return (Path(out) / "loadersim" / "_core.pyi").read_text()


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="compare with the checked-in stubs instead of writing")
    args = ap.parse_args()
    text = generate()
    if args.check:
        if STUB.read_text() != text:
            print(f"{STUB} is stale: run {Path(__file__).name}", file=sys.stderr)
            return 1
        return 0
    STUB.write_text(text)
    print(f"wrote {STUB} ({text.count(chr(10))} lines)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

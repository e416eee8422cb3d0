"""Write docs/configuration.md, every configuration key with its type, unit, default, range and meaning, from the
C++ configuration table (cpp/config/src/schema.cpp, bound as loadersim._core.config_markdown). A test regenerates
it and fails if the checked-in file differs: run this after changing the table.

    .venv/bin/python scripts/gen_config_docs.py            # rewrite docs/configuration.md
    .venv/bin/python scripts/gen_config_docs.py --check    # exit 1 if it is stale
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

DOC = Path(__file__).resolve().parents[1] / "docs" / "configuration.md"


def main() -> int:
    from loadersim import _core

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="compare with the checked-in file instead of writing")
    args = ap.parse_args()
    text = _core.config_markdown()
    if args.check:
        if not DOC.exists() or DOC.read_text() != text:
            print(f"{DOC} is stale: run {Path(__file__).name}", file=sys.stderr)
            return 1
        return 0
    DOC.write_text(text)
    print(f"wrote {DOC} ({text.count(chr(10))} lines)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

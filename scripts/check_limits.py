"""The size limits of the tree (issue 13): no function over 120 lines and no source file over 800 lines, in cpp/
and python/. Function lengths are lizard's (https://github.com/terryyin/lizard), counted from the signature to
the closing line, docstrings and comments included. Prints each breach and exits 1 if there is one.

    .venv/bin/python scripts/check_limits.py
"""

from __future__ import annotations

import sys
from pathlib import Path

import lizard

ROOT = Path(__file__).resolve().parents[1]
MAX_FUNCTION_LINES = 120
MAX_FILE_LINES = 800
SUFFIXES = {".cpp", ".hpp", ".py"}


def sources() -> list[Path]:
    return sorted(p for d in ("cpp", "python") for p in (ROOT / d).rglob("*") if p.suffix in SUFFIXES)


def main() -> int:
    breaches = []
    for path in sources():
        rel = path.relative_to(ROOT)
        lines = path.read_text(encoding="utf-8").count("\n")
        if lines > MAX_FILE_LINES:
            breaches.append(f"{rel}: {lines} lines (limit {MAX_FILE_LINES})")
        for fn in lizard.analyze_file(str(path)).function_list:
            if fn.length > MAX_FUNCTION_LINES:
                breaches.append(f"{rel}:{fn.start_line}: {fn.name} is {fn.length} lines (limit {MAX_FUNCTION_LINES})")
    for b in breaches:
        print(b)
    print(f"{len(sources())} files checked: {len(breaches)} over the limits", file=sys.stderr)
    return 1 if breaches else 0


if __name__ == "__main__":
    raise SystemExit(main())

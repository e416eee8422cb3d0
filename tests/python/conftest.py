import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("LOADERSIM_CPP_BUILD", ROOT / "build" / "cpp"))
EXE = BUILD / "cpp" / "cli" / "loadersim-controller"


@pytest.fixture(scope="session")
def exe():
    """The controller binary (scripts/test.sh builds it before running pytest)."""
    if not EXE.exists():
        pytest.skip(f"{EXE} not built (scripts/test.sh builds it before running pytest)")
    return EXE


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def mech():
    import loadersim

    return loadersim.Mechanism.default()

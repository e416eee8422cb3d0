import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("LOADERSIM_CPP_BUILD", ROOT / "build" / "cpp"))
EXE = BUILD / "cpp" / "cli" / "loadersim-controller"


def require_built(path: Path) -> Path:
    """`path`, a program scripts/test.sh builds before pytest runs. Missing under the test command (which sets
    LOADERSIM_REQUIRE_BUILT=1) it fails the test; missing in a plain `pytest` run it skips it, saying why."""
    if not path.exists():
        message = f"{path} not built (scripts/test.sh builds it before running pytest)"
        if os.environ.get("LOADERSIM_REQUIRE_BUILT") == "1":
            pytest.fail(message)
        pytest.skip(message)
    return path


@pytest.fixture(scope="session")
def exe():
    """The controller binary (scripts/test.sh builds it before running pytest)."""
    return require_built(EXE)


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def mech():
    import loadersim

    return loadersim.Mechanism.default()

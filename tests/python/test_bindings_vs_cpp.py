"""The bindings return what the C++ library computes: the same states through build/cpp/tests/reference_dump
(built by scripts/test.sh before pytest runs) and through loadersim."""

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import loadersim

DUMP = Path(os.environ.get("LOADERSIM_CPP_BUILD", Path(__file__).resolve().parents[2] / "build" / "cpp")) / "tests"


@pytest.fixture(scope="module")
def reference():
    from conftest import require_built

    exe = require_built(DUMP / "reference_dump")
    return json.loads(subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout)


def test_bindings_agree_with_cpp(reference, mech):
    assert len(reference) == 4
    for r in reference:
        s = mech.inverse(*r["roll_pitch"])
        np.testing.assert_allclose(s, r["s"], rtol=0, atol=1e-15)
        s = np.array(r["s"])
        np.testing.assert_allclose(mech.inverse_dynamics(s, r["s_dot"], r["s_ddot"]), r["F"], rtol=1e-14, atol=1e-12)
        np.testing.assert_allclose(mech.mass_matrix(s).ravel(), r["M"], rtol=1e-14, atol=1e-12)
        np.testing.assert_allclose(mech.angular_jacobian(s).ravel(), r["J_omega"], rtol=1e-14, atol=1e-14)
        m = mech.motion(s, r["s_dot"], r["s_ddot"])
        np.testing.assert_allclose(m["omega"], r["omega"], rtol=1e-14, atol=1e-14)
        np.testing.assert_allclose(m["a_com"], r["a_com"], rtol=1e-14, atol=1e-12)
        p = mech.forward(s)
        np.testing.assert_allclose(p.R.ravel(), r["R"], rtol=0, atol=1e-15)
        np.testing.assert_allclose(p.origin, r["origin"], rtol=0, atol=1e-15)
        assert isinstance(loadersim.__version__, str)

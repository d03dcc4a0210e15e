"""Regenerate tests/golden/frequencies.yaml from the current code, deliberately.

Usage (from the repository root)::

    python tests/golden/regenerate.py

Then read the diff: a change of any stored frequency beyond its tolerance is a change of the
physics or of the numerics and must be explained in the commit that updates the file.
"""

import datetime
import platform
import subprocess
from pathlib import Path

import yaml

from studies import __version__
from studies.config import BUILTIN_BODIES, builtin_config
from studies.models.modes import modal_analysis

GOLDEN = Path(__file__).with_name("frequencies.yaml")

# Why 1e-9: every built-in body has about 600 DOF; ARPACK converges its eigenvalues to machine
# precision times the condition of K - shift M (about 1e6 here), so reruns on other BLAS or
# platforms agree to about 1e-12. Any physics change (element, mass, property) moves the
# frequencies by far more than 1e-9.
TOLERANCE = 1e-9

HEADER = """\
# Regression values: natural frequencies of the built-in carbodies (studies/config/defaults/*.yaml).
# Provenance: computed by this code (see generated_by); the first vertical bending frequency of
# each Euler-Bernoulli body is also checked against its closed form in tests/test_golden.py, so
# this file guards the other modes and the exact numerics, not the physics alone.
# Regenerate deliberately with:  python tests/golden/regenerate.py   (then review the diff)
"""


def _commit():
    try:
        return subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, check=True
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def golden_data():
    """Frequencies and labels of every built-in body, as stored in the golden file."""
    bodies = {}
    for name in sorted(BUILTIN_BODIES):
        result = modal_analysis(builtin_config(name))
        bodies[name] = {
            "config": f"studies/config/defaults/{name}.yaml",
            "modes": [
                {"label": label, "frequency_hz": float(f)}
                for label, f in zip(result.modes.labels, result.modes.frequency_hz, strict=True)
            ],
        }
    return {
        "generated_by": (
            f"carbody {__version__} at commit {_commit()}, python {platform.python_version()}, "
            f"{datetime.date.today().isoformat()}, python tests/golden/regenerate.py"
        ),
        "tolerance_relative": TOLERANCE,
        "bodies": bodies,
    }


if __name__ == "__main__":
    from studies.files import write_text_atomic

    write_text_atomic(GOLDEN, HEADER + yaml.safe_dump(golden_data(), sort_keys=False, width=100))
    print(f"wrote {GOLDEN}")

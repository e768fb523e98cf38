import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SHARED = ROOT.parent / "shared"
# Workers and subprocesses must not oversubscribe the two cores.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
sys.path.insert(0, str(ROOT))


@pytest.fixture(scope="session")
def robots_sheet():
    """The sourced parameter sheet (shared/reference/robots.json), when it is beside the checkout."""
    import json

    path = SHARED / "reference" / "robots.json"
    if not path.exists():
        pytest.skip("shared/reference/robots.json is not beside this checkout")
    return json.loads(path.read_text())

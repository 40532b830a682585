"""Where the tests find their data and the repository."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]  # the repository: pyproject.toml, docs/
DATA = ROOT / "tests" / "data"  # URDF files, the bad-input corpus

"""The arm of an experiment: a built-in robot by name, or a chain of a URDF file
(``urdf = "arm.urdf"``, ``base_link``, ``tip_link`` in a spec).

A URDF spec records the file's SHA-256 when it is read, so that a store's results always
belong to one arm: a run (or resumed run) whose file has since changed stops with a clear
error instead of mixing two arms' results. Reports need only the spec, not the file.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from eosma.bench.errors import SpecError
from eosma.kinematics import Chain, get_robot


@dataclass(frozen=True)
class UrdfSource:
    """A chain of a URDF file: from ``base_link`` (default: the root) to ``tip_link``
    (default: the only leaf), the file holding ``sha256``."""

    path: str
    base_link: str | None = None
    tip_link: str | None = None
    sha256: str = ""

    @classmethod
    def read(cls, path: str | Path, base_link: Any = None, tip_link: Any = None
             ) -> UrdfSource:
        """The source of ``path`` as it is now; the chain is built once, so that a bad file
        or link name fails here, when the spec is read."""
        for key, value in (("base_link", base_link), ("tip_link", tip_link)):
            if value is not None and (not isinstance(value, str) or not value):
                raise SpecError(f"{key} must be a link name, got {value!r}")
        source = cls(str(Path(path).resolve()), base_link, tip_link, file_sha256(path))
        source.chain()
        return source

    def chain(self) -> Chain:
        """The chain, after checking that the file is the one the spec was made with."""
        if self.sha256 and file_sha256(self.path) != self.sha256:
            raise SpecError(f"the URDF file {self.path} has changed since this experiment "
                            "was made (its SHA-256 differs); restore it, or run the spec into "
                            "a new --out")
        return _load(self)

    def to_dict(self) -> dict[str, Any]:
        return {"urdf": self.path, "base_link": self.base_link, "tip_link": self.tip_link,
                "urdf_sha256": self.sha256}


def file_sha256(path: str | Path) -> str:
    """The SHA-256 of a file's bytes (hex), or a SpecError saying why it cannot be read."""
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError as exc:
        raise SpecError(f"cannot read the URDF file {path}: {exc}") from None


@lru_cache(maxsize=8)
def _load(source: UrdfSource) -> Chain:
    from eosma.kinematics.urdf import URDFError, load_urdf

    try:
        return load_urdf(source.path, base_link=source.base_link, tip_link=source.tip_link,
                         name=Path(source.path).stem)
    except (URDFError, ValueError) as exc:  # a bad link name, joint limits, …
        raise SpecError(f"{source.path}: {exc}") from None


def experiment_chain(robot: str, urdf: UrdfSource | None) -> Chain:
    """The chain of an experiment: its URDF source's, else the built-in ``robot``."""
    if urdf is not None:
        return urdf.chain()
    return get_robot(robot)

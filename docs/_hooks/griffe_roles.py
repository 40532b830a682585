"""A griffe extension for the API reference: eosma's docstrings are written with Sphinx roles
(``:func:`eosma.solve_ik```, ``:class:`~eosma.Pose```); the reference shows them as code
(the role and a ``~`` dropped), and Sphinx's double backquotes as Markdown's single ones."""

from __future__ import annotations

import re
from typing import Any

import griffe

ROLE = re.compile(r":(?:func|class|mod|meth|attr|data|exc|obj|const):`~?([^`]+)`")
LITERAL = re.compile(r"``([^`]+)``")


class SphinxRoles(griffe.Extension):
    """Rewrites each docstring as it is loaded."""

    def on_instance(self, *, obj: griffe.Object, **kwargs: Any) -> None:
        if obj.docstring is not None:
            text = ROLE.sub(lambda m: f"`{m.group(1)}`", obj.docstring.value)
            obj.docstring.value = LITERAL.sub(lambda m: f"`{m.group(1)}`", text)

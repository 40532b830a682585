"""MkDocs hooks of the documentation site: pages generated at build time, so they cannot drift
from what they describe.

* ``cli.md``: the command-line reference, each command's ``--help`` as argparse prints it
  (:func:`cli_reference`, from :func:`eosma.cli.parser.build_parser`);
* ``changelog.md``: the repository's ``CHANGELOG.md``.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
WIDTH = "100"  # argparse wraps help at $COLUMNS


def _commands(parser: argparse.ArgumentParser, prefix: str) -> list[tuple[str, Any]]:
    """(``eosma solve``, its parser) for every command and nested command, in parser order."""
    out = [(prefix, parser)]
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                out.extend(_commands(sub, f"{prefix} {name}"))
    return out


def cli_reference() -> str:
    """The command-line reference page: every command's help, as ``eosma … --help`` prints
    it."""
    from eosma.cli.parser import build_parser

    saved = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = WIDTH
    try:
        commands = _commands(build_parser(), "eosma")
        parts = ["# Command line", "",
                 "Generated from the argument parser when the site is built: each section is "
                 "what `--help` prints. Exit status: 0 done, 1 a solve missed its success rule "
                 "(the best found is still printed), 2 bad input (one line on stderr), 130 "
                 "interrupted. `python -m eosma` is the same command.", ""]
        parts += [f"- [`{name}`](#{_anchor(name)})" for name, _ in commands]
        for name, parser in commands:
            parts += ["", f"## {name} {{#{_anchor(name)}}}", "", "```text",
                      parser.format_help().rstrip(), "```"]
    finally:
        if saved is None:
            del os.environ["COLUMNS"]
        else:
            os.environ["COLUMNS"] = saved
    return "\n".join(parts) + "\n"


def _anchor(command: str) -> str:
    return command.replace(" ", "-")


def changelog() -> str:
    """The repository's CHANGELOG.md, its links into ``docs/`` made relative to the site."""
    return (ROOT / "CHANGELOG.md").read_text(encoding="utf-8").replace("](docs/", "](")


def on_files(files: Any, config: Any) -> Any:
    """MkDocs' hook: the generated pages join the site's files."""
    from mkdocs.structure.files import File

    for name, text in (("cli.md", cli_reference()), ("changelog.md", changelog())):
        files.append(File.generated(config, name, content=text))
    return files

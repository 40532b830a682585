"""The documentation site's promises (docs/, mkdocs.yml), as tests/test_readme.py checks the
README's: every code block of a guide page runs (Python blocks in one namespace per page, in
order; each ``eosma …`` line of a bash block through :func:`eosma.cli.main`, exit 0; TOML
blocks load as the goals or study spec they show; text blocks that show a command name only
real commands and options), every public name has an entry in the API reference, the CLI
reference covers every command and option, dotted ``eosma.`` names in the README and the
guide resolve, and the race table is the measured one.

Pages left out, and why: ``docs/results/`` holds archived study reports, each with the
commands that produced it (hours of CPU); ``docs/extending.md``'s blocks run in
tests/optim/test_plugins.py. The strict build itself runs in .ci/run's docs step, which also
runs :func:`test_the_site_builds_strict_with_every_public_name` (skipped without mkdocs)."""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import os
import re
import shlex
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

import eosma
import eosma.goals
import eosma.ik
from eosma.cli import main
from eosma.cli.parser import build_parser

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
ELSEWHERE = {"extending.md": "tests/optim/test_plugins.py"}
PAGES = sorted(p for p in DOCS.rglob("*.md")
               if "results" not in p.relative_to(DOCS).parts[:1]
               and p.relative_to(DOCS).as_posix() not in ELSEWHERE)
BLOCK = re.compile(r"^```(\w+)[^\n]*\n(.*?)^```", re.S | re.M)


def blocks(text: str) -> list[tuple[str, str]]:
    """(language, body) of every fenced code block, in order."""
    return [(m.group(1), m.group(2)) for m in BLOCK.finditer(text)]


def _load_hooks():
    spec = importlib.util.spec_from_file_location("docs_site_hooks",
                                                  DOCS / "_hooks" / "site.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _parsers() -> dict[str, argparse.ArgumentParser]:
    """``eosma solve`` → its parser, for every command and nested command."""
    return dict(_load_hooks()._commands(build_parser(), "eosma"))


def _options(parser: argparse.ArgumentParser) -> set[str]:
    return {opt for action in parser._actions for opt in action.option_strings}


def test_pages_left_out_are_run_elsewhere():
    for page, test in ELSEWHERE.items():
        assert (DOCS / page).is_file()
        assert page in (ROOT / test).read_text(encoding="utf-8")


def test_every_guide_page_is_in_the_nav_and_found():
    """The nav names each page under docs/ once (MkDocs' strict build fails on a page the nav
    names but that is missing; this catches a page left out of the nav)."""
    nav = re.findall(r":\s*([\w/.-]+\.md)\s*$", (ROOT / "mkdocs.yml").read_text(), re.M)
    on_disk = {p.relative_to(DOCS).as_posix() for p in DOCS.rglob("*.md")
               if p.relative_to(DOCS).parts[0] != "results"}
    generated = {"cli.md", "changelog.md"}
    assert sorted(set(nav) - generated) == sorted(on_disk)
    assert generated <= set(nav) and not generated & on_disk


def _run_toml(body: str, tmp: Path) -> None:
    data = tomllib.loads(body)
    if "goals" in data:
        for entry in data["goals"]:
            kwargs = {k: v for k, v in entry.items() if k != "kind"}
            getattr(eosma.goals, entry["kind"])(**kwargs)
    else:
        from eosma.bench.catalog import load_spec

        spec = tmp / "spec.toml"
        spec.write_text(body, encoding="utf-8")
        assert load_spec(spec).name == data["name"]


def _check_synopsis(body: str, parsers: dict[str, argparse.ArgumentParser]) -> None:
    """Each ``eosma …`` line of a text block names a real command and its real options."""
    for line in body.splitlines():
        words = line.split()
        if not words or words[0] != "eosma":
            continue
        command = "eosma"
        for word in words[1:]:
            if f"{command} {word}" in parsers:
                command = f"{command} {word}"
            else:
                break
        assert command != "eosma" or words[1] == "--version", line
        listed = set(re.findall(r"(?<![\w-])--[a-z][a-z0-9-]*", line))
        missing = listed - _options(parsers[command])
        assert not missing, f"{line!r}: {command} has no {sorted(missing)}"


@pytest.mark.parametrize("page", PAGES, ids=[p.relative_to(DOCS).as_posix() for p in PAGES])
def test_the_code_blocks_of_a_page_run(page, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)  # files the blocks write land here
    namespace: dict = {"__name__": "__docs__"}
    parsers = _parsers()
    for lang, body in blocks(page.read_text(encoding="utf-8")):
        if lang == "python":
            exec(compile(body, str(page), "exec"), namespace)
        elif lang == "bash":
            for line in filter(None, (raw.strip() for raw in body.splitlines())):
                words = shlex.split(line, comments=True)
                assert words[0] == "eosma", f"{page.name}: a bash line that is not eosma's: "
                assert main(words[1:]) == 0, line
        elif lang == "toml":
            _run_toml(body, tmp_path)
        elif lang == "text":
            _check_synopsis(body, parsers)
        else:
            pytest.fail(f"{page.name}: a {lang} block, which this test does not run")
    capsys.readouterr()


def _entries() -> dict[str, object]:
    """``::: path`` of the API pages → the object it names."""
    found = {}
    for page in sorted((DOCS / "api").glob("*.md")):
        for path in re.findall(r"^::: ([\w.]+)", page.read_text(encoding="utf-8"), re.M):
            module, _, name = path.rpartition(".")
            try:
                found[path] = importlib.import_module(path)
            except ImportError:
                found[path] = getattr(importlib.import_module(module), name)
    return found


def _public() -> dict[str, object]:
    names = {f"eosma.{n}": getattr(eosma, n) for n in eosma.__all__}
    names |= {f"eosma.ik.{n}": getattr(eosma.ik, n) for n in eosma.ik.__all__}
    names |= {f"eosma.goals.{n}": getattr(eosma.goals, n) for n in eosma.goals.__all__}
    return names


def test_every_public_name_has_an_api_entry():
    """Each name of ``eosma.__all__``, ``eosma.ik.__all__`` and ``eosma.goals.__all__`` is
    documented by an entry that names the object itself (or by its module's entry, which
    renders the module's ``__all__``)."""
    entries = _entries()
    shown = {id(obj) for obj in entries.values()}
    modules = [obj for obj in entries.values() if isinstance(obj, type(eosma))]
    for name, obj in _public().items():
        by_module = any(name.rpartition(".")[2] in getattr(m, "__all__", ()) and
                        getattr(m, name.rpartition(".")[2]) is obj for m in modules)
        assert id(obj) in shown or by_module, f"{name} has no entry in docs/api/"


def test_the_cli_reference_covers_every_command_and_option():
    text = _load_hooks().cli_reference()
    parsers = _parsers()
    assert len(parsers) >= 12
    for command, parser in parsers.items():
        section = text.split(f"## {command} {{#")[1].split("\n## ")[0]
        for option in _options(parser):
            assert option in section, f"{command} {option} is missing from the reference"


DOTTED = re.compile(r"`(eosma(?:\.[A-Za-z_]\w*)+)")
NOT_NAMES = {"eosma.algorithms"}  # the entry-point group of plugin algorithms


def test_dotted_names_in_the_readme_and_guide_resolve():
    """``eosma.optim.base.minimize_multi`` was named in the README and did not exist; every
    dotted name the README or a guide page shows resolves after ``import eosma``."""
    texts = [ROOT / "README.md", *PAGES, DOCS / "extending.md"]
    names = {n for path in texts for n in DOTTED.findall(path.read_text(encoding="utf-8"))}
    assert "eosma.ik.get_ik_method" in names and len(names) > 10
    for dotted in sorted(names - NOT_NAMES):
        obj = eosma
        for part in dotted.split(".")[1:]:
            assert hasattr(obj, part), f"{dotted}: no {part!r}"
            obj = getattr(obj, part)


def _race_rows() -> list[str]:
    sys.path.insert(0, str(ROOT / "benchmarks"))
    try:
        import race_figure
    finally:
        sys.path.remove(str(ROOT / "benchmarks"))
    return race_figure.table_rows()


def test_the_race_tables_are_the_measured_race():
    """The README's and the performance page's race tables are benchmarks/data/race.json's
    (benchmarks/race_figure.py), row for row."""
    rows = _race_rows()
    for path in (ROOT / "README.md", DOCS / "guide" / "performance.md"):
        text = path.read_text(encoding="utf-8")
        assert "\n".join(rows) in text, f"{path.name}: its race table is not race.json's"


def test_the_site_builds_strict_with_every_public_name(tmp_path):
    """mkdocs build --strict (a broken link, a missing reference or a docstring warning
    fails it), and every public name has its anchor in the rendered API pages."""
    pytest.importorskip("mkdocs")
    pytest.importorskip("mkdocstrings")
    site = tmp_path / "site"
    env = {**os.environ, "NO_MKDOCS_2_WARNING": "1"}  # Material's banner about MkDocs 2
    run = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "-d",
                          str(site)], cwd=ROOT, capture_output=True, text=True, env=env)
    assert run.returncode == 0, run.stderr[-3000:]  # not -q: it hides what strict counts
    assert "WARNING" not in run.stderr, run.stderr[-3000:]
    html = "".join(p.read_text(encoding="utf-8") for p in (site / "api").rglob("*.html"))
    anchors = set(re.findall(r'id="(eosma[\w.]*)"', html))
    for name in _public():
        short = name.rpartition(".")[2]
        assert any(a.rpartition(".")[2] == short for a in anchors), f"{name} not rendered"
    cli = (site / "cli" / "index.html").read_text(encoding="utf-8")
    assert "--targets-file" in cli and "eosma-bench-run" in cli

"""The README and the pages in docs/ say what the tool does: every example is run.

* ``console`` blocks: each ``$ fingerlike ...`` runs, exits 0, and prints every line
  shown after it (a line with ``…`` stands for what is left out);
* ``sh`` blocks: each ``fingerlike ...`` line runs and exits 0 (globs expand in the
  repository, as a shell would there);
* ``python`` blocks run;
* ``yaml`` blocks that are whole network files (``fingerlike: 1``) solve to their
  own ``expect:``;
* every relative link points at a file that exists.

Commands run in a fresh folder with the repository's ``networks/`` beside them, so
``-o out/`` writes there and bundled names resolve as anywhere.
"""

import glob
import re
import shlex
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
PAGES = [README, *sorted((ROOT / "docs").glob("*.md"))]
BLOCK = re.compile(r"```(\w*)\n(.*?)```", flags=re.S)
NEEDS_DOT = re.compile(r"\bdraw\b.*-o\s+\S+\.(svg|png|pdf)\b")
SKIPPED = {  # commands that need what only the reader has
    "--template-dir my_templates/": "the reader's own templates",
}


def blocks(kind: str):
    for page in PAGES:
        for lang, body in BLOCK.findall(page.read_text(encoding="utf-8")):
            if lang == kind:
                yield page, body


def page_id(page: Path) -> str:
    return str(page.relative_to(ROOT))


def commands():
    """(page, command, expected output lines) of every console and sh block."""
    for page, body in blocks("console"):
        for chunk in re.split(r"^\$ ", body, flags=re.M)[1:]:
            command, *shown = chunk.rstrip("\n").split("\n")
            yield page, command, [line for line in shown if line.strip() and "…" not in line]
    for page, body in blocks("sh"):
        for line in body.splitlines():
            if line.startswith("fingerlike "):
                yield page, line.split("  #")[0].split(" # ")[0].strip(), []


COMMANDS = list(commands())


@pytest.fixture
def folder(tmp_path, monkeypatch):
    (tmp_path / "networks").symlink_to(ROOT / "networks")
    monkeypatch.chdir(tmp_path)
    return tmp_path


@pytest.mark.parametrize("page, command, shown", COMMANDS,
                         ids=[f"{page_id(p)}:{c[:50]}" for p, c, _ in COMMANDS])
def test_every_command_runs_and_prints_what_the_page_shows(folder, page, command, shown):
    from fingerlike_cli.cli import main

    for marker, reason in SKIPPED.items():
        if marker in command:
            pytest.skip(reason)
    if NEEDS_DOT.search(command) and shutil.which("dot") is None:
        pytest.skip("Graphviz `dot` is not installed")
    args = []
    for word in shlex.split(command)[1:]:
        expanded = sorted(glob.glob(word)) if any(c in word for c in "*?[") else [word]
        args += expanded or [word]
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 0, f"{page_id(page)}: `{command}` exited {result.exit_code}:\n" \
                                  f"{result.output}"
    printed = [line.rstrip() for line in result.output.splitlines()]
    for line in shown:
        assert line.rstrip() in printed, f"{page_id(page)}: `{command}` no longer prints\n{line}"


@pytest.mark.parametrize("page, body", list(blocks("python")),
                         ids=[page_id(p) for p, _ in blocks("python")])
def test_every_python_example_runs(folder, page, body):
    exec(compile(body, str(page), "exec"), {"__name__": "docs_example"})


def network_blocks():
    return [(page, body) for page, body in blocks("yaml") if body.startswith("fingerlike: 1")]


@pytest.mark.parametrize("page, body", network_blocks(),
                         ids=[page_id(p) for p, _ in network_blocks()])
def test_every_network_shown_solves_to_its_expectation(page, body):
    from fingerlike_cli.expectations import compare_expectation
    from fingerlike_cli.loader import load_text
    from fingerlike_cli.model import build_network
    from fingerlike_cli.torques import actuator_torques

    network = build_network(load_text(body, page_id(page)), page_id(page))
    assert network.expect is not None
    assert compare_expectation(network, actuator_torques(network)) == []


def test_the_file_format_page_shows_a_whole_network():
    assert any(page.name == "network-file.md" for page, _ in network_blocks())


@pytest.mark.parametrize("page", PAGES, ids=page_id)
def test_every_relative_link_points_at_a_file(page):
    for target in re.findall(r"\]\(([^)#]+)\)", page.read_text(encoding="utf-8")):
        if "://" not in target:
            assert (page.parent / target).exists(), f"{page_id(page)} links to missing {target}"


def test_readme_shows_the_two_setup_commands():
    text = README.read_text(encoding="utf-8")
    assert "pip install . && fingerlike solve buchner" in text
    assert "pip install '.[test]' && pytest" in text


def test_readme_links_every_page_in_docs():
    text = README.read_text(encoding="utf-8")
    for page in PAGES[1:]:
        assert f"(docs/{page.name})" in text, f"the README does not link docs/{page.name}"


def test_readme_lists_every_dependency_pip_installs():
    pyproject = (ROOT / "pyproject.toml").read_text()  # no tomllib on Python 3.10
    lists = re.findall(r"^(?:dependencies|test) = \[(.*?)\]", pyproject, flags=re.S | re.M)
    wanted = [name for block in lists for name in re.findall(r'"([A-Za-z0-9_.-]+)', block)]
    assert "matplotlib" in wanted and "hypothesis" in wanted
    setup = README.read_text(encoding="utf-8").split("## A tour")[0].lower()
    for name in wanted:
        assert name.lower() in setup, f"the README's set-up does not name {name}"


def test_ci_runs_the_readme_test_command_and_the_long_fuzz_run():
    ci = (ROOT / ".ci" / "run").read_text()
    assert "pip install '.[test]' && pytest\n" in ci
    assert "--hypothesis-profile=long tests/test_fuzz.py" in ci
    assert "pytest --hypothesis-profile=long tests/test_fuzz.py" in README.read_text()



def test_the_layout_names_every_module():
    layout = (ROOT / "docs" / "development.md").read_text(encoding="utf-8")
    modules = [p.stem for p in (ROOT / "fingerlike_cli").glob("*.py") if not p.stem.startswith("_")]
    missing = [m for m in modules if not re.search(rf"\b{m}\b", layout)]
    assert not missing, f"docs/development.md's layout does not name {missing}"

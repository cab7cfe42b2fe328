"""The README and the docs pages read as a reference: short pages, a layout that names the tree."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


def _layout_block() -> str:
    readme = (ROOT / "README.md").read_text()
    section = readme.split("## Layout", 1)[1]
    return section.split("```", 2)[1]


def test_the_readme_layout_names_every_package_and_top_level_module() -> None:
    block = _layout_block()
    package = ROOT / "src" / "privnav"
    names = [p.name + "/" for p in package.iterdir() if (p / "__init__.py").is_file()]
    names += [p.name for p in package.glob("*.py") if p.name != "__init__.py"]
    missing = [name for name in sorted(names) if not re.search(rf"(^|\s){re.escape(name)}", block)]
    assert not missing, f"README's layout does not name {missing}"
    # and names nothing that is not there
    listed = re.findall(r"(?m)^  ([a-z_]+(?:\.py|/))", block)
    assert set(listed) <= set(names), sorted(set(listed) - set(names))


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_no_page_is_over_400_lines(page: Path) -> None:
    assert len(page.read_text().splitlines()) <= 400


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_a_pages_links_resolve(page: Path) -> None:
    missing = [
        target
        for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", page.read_text())
        if not target.startswith(("http", "mailto:")) and not (page.parent / target).exists()
    ]
    assert not missing, missing


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_the_source_files_a_page_names_exist(page: Path) -> None:
    named = re.findall(
        r"\b((?:src|benchmarks|tools|configs)/[\w/.-]+\.(?:py|yaml))\b", page.read_text()
    )
    missing = sorted({path for path in named if not (ROOT / path).is_file()})
    assert not missing, missing


def _tracked(prefix: str) -> list[Path]:
    import subprocess

    listed = subprocess.run(
        ["git", "ls-files", "-z", prefix], cwd=ROOT, capture_output=True, check=True
    ).stdout.split(b"\0")
    return [ROOT / name.decode() for name in listed if name and (ROOT / name.decode()).is_file()]


def test_results_stay_small_and_hold_no_scripts() -> None:
    """docs/results keeps each result's summary, config and figures; the rows of superseded
    candidates are in one rows.tar.xz an area; helpers live in benchmarks/ or tools/, linted."""
    files = _tracked("docs/results")
    assert files, "git ls-files found nothing under docs/results"
    size = sum(p.stat().st_size for p in files)
    assert size <= 15 * 10**6, f"docs/results holds {size / 1e6:.1f} MB tracked (at most 15)"
    scripts = [str(p.relative_to(ROOT)) for p in files if p.suffix in (".py", ".sh")]
    assert not scripts, scripts


def test_no_word_of_the_making_reaches_the_product() -> None:
    """Users cannot know what a stop or an issue number was: the README, the docs pages, the
    package and its CLI help, the configs, benchmarks, tools and model cards name map formats,
    configs and dates instead."""
    making = re.compile(r"\b(stops? [0-9]+|issue [0-9]+)\b", re.IGNORECASE)
    files = [*PAGES, *(ROOT / "src" / "privnav").rglob("*.py"), *(ROOT / "configs").glob("*")]
    files += [*(ROOT / "benchmarks").glob("*.py"), *(ROOT / "tools").glob("*.py")]
    files += [*(ROOT / "models").rglob("*.md")]
    found = [
        f"{p.relative_to(ROOT)}: {m.group(0)}"
        for p in files
        for m in making.finditer(p.read_text())
    ]
    assert not found, found


def test_records_date_their_sessions() -> None:
    """The records beside the results keep their version names and issue numbers, but name a
    working session by its date, as `git grep -i -E "stops? [0-9]+" -- 'docs/*.md'` checks."""
    stop = re.compile(r"\bstops? [0-9]+", re.IGNORECASE)
    pages = _tracked("docs")
    assert any(p.name == "HISTORY.md" for p in pages), "no HISTORY.md tracked under docs/"
    found = [
        f"{p.relative_to(ROOT)}: {m.group(0)}"
        for p in pages
        if p.suffix == ".md"
        for m in stop.finditer(p.read_text())
    ]
    assert not found, found


def test_no_tracked_file_outside_tests_names_an_absolute_path_or_a_fixed_temp_file() -> None:
    """Scripts and records run and read from any checkout."""
    import subprocess

    listed = subprocess.run(
        ["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True
    ).stdout.split(b"\0")
    absolute = re.compile(rb"(^|[\s\"'=(])/(?:work|root|home|tmp|usr|opt|proc|var|etc)/[\w.-]+")
    found = []
    for name in filter(None, listed):
        path = ROOT / name.decode()
        if name.startswith(b"tests/") or not path.is_file() or path.stat().st_size > 2**20:
            continue
        data = path.read_bytes()
        if b"\0" in data[:1024]:  # binary
            continue
        found += [f"{name.decode()}: {m.group(0).strip()!r}" for m in absolute.finditer(data)]
    assert not found, found[:20]

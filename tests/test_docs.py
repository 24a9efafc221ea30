"""Every pointer at a document in the code, tests, config and docs leads to a file (and heading) in the
repository: the project's physics and design notes live in docs/, nowhere else."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SOURCES = ["rtgel", "scripts", "tests", "workflow", "benchmarks", "docs", "data", "configs"]
TOP_FILES = ["README.md", "config.yaml", "Snakefile"]
POINTER = re.compile(r"docs/([A-Za-z0-9_-]+\.md)(#[A-Za-z0-9_-]+)?")


def _files():
    for name in TOP_FILES:
        yield ROOT / name
    for folder in SOURCES:
        for path in (ROOT / folder).rglob("*"):
            if path.is_file() and path.suffix in {".py", ".smk", ".md", ".yaml", ".rst", ".csv", ""}:
                yield path


def _anchors(doc: Path) -> set[str]:
    """GitHub-style anchors of a Markdown file's headings (lower case, spaces to hyphens)."""
    anchors = set()
    for line in doc.read_text().splitlines():
        m = re.match(r"#+\s+(.*)", line)
        if m:
            slug = re.sub(r"[^\w\- ]", "", m.group(1).strip().lower()).replace(" ", "-")
            anchors.add(slug)
    return anchors


def test_document_pointers_resolve():
    """Reference: the repository's own docs/ folder; a pointer at a missing file or heading fails."""
    broken = []
    for path in _files():
        if path == Path(__file__).resolve():
            continue
        for m in POINTER.finditer(path.read_text(errors="replace")):
            doc = ROOT / "docs" / m.group(1)
            if not doc.exists():
                broken.append(f"{path.relative_to(ROOT)}: {m.group(0)} (no such file)")
            elif m.group(2) and m.group(2)[1:] not in _anchors(doc):
                broken.append(f"{path.relative_to(ROOT)}: {m.group(0)} (no such heading)")
    assert not broken, "\n".join(broken)


def test_no_pointers_outside_the_repository():
    """Reference: the notes outside the repository are not part of the project; nothing may cite them."""
    outside = re.compile(r"\b(PHYSICS|DESIGN)\.md\b|\.\./shared/")
    hits = [
        f"{path.relative_to(ROOT)}:{i}"
        for path in _files()
        if path != Path(__file__).resolve()
        for i, line in enumerate(path.read_text(errors="replace").splitlines(), 1)
        if outside.search(line)
    ]
    assert not hits, hits

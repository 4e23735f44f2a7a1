"""The repository stands alone: every ``docs/… §N`` reference names a section that exists,
and no file names a document or path outside the repository, or an issue number."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest
from helpers import REPO

TEXT_SUFFIXES = {".py", ".md", ".yaml", ".yml", ".toml", ".cfg", ".txt", ".xml", ".sh", ".json", ""}

# "docs/model.md §3.5", "docs/model.md §2, §5.3", "docs/model.md §3.2–§3.4"
DOC_REF = re.compile(r"docs/([\w/.-]+\.md)((?:[ ,]*(?:and |–|-)?\s*§\d+(?:\.\d+)*)+)")
SECTION_NUMBER = re.compile(r"§(\d+(?:\.\d+)*)")
HEADING = re.compile(r"^#{1,6}\s+(\d+(?:\.\d+)*)[.\s]", re.M)

# Written in pieces so that this file does not match its own patterns.
OUTSIDE = [
    ("a note kept outside the repository", re.compile("MODEL" r"\.md|ROS2" "_NOTES|ENGINE" "_NOTES")),
    ("the shared folder beside the checkout", re.compile(r"(?<![\w-])shared" "/")),
    ("an issue number", re.compile(r"\bissues?" r" #?\d")),
    ("an absolute path of a workstation", re.compile(r"(?<![\w.])/(?:work|root|home)/")),
]


def repository_files() -> list[Path]:
    """Tracked files and new files git does not ignore (what a commit would hold)."""
    out = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard"], cwd=REPO,
                         capture_output=True, text=True, check=True).stdout.split()
    return [REPO / p for p in sorted(set(out)) if (REPO / p).is_file()]


def text_files() -> list[Path]:
    return [p for p in repository_files() if p.suffix in TEXT_SUFFIXES and b"\0" not in p.read_bytes()[:4096]]


def shown(path: Path) -> str:
    return str(path.relative_to(REPO)) if path.is_relative_to(REPO) else path.name


def sections(doc: Path) -> set[str]:
    return set(HEADING.findall(doc.read_text()))


def bad_section_references(files: list[Path]) -> list[str]:
    """``file:line: docs/x.md §N`` for each reference to a missing document or section."""
    cache: dict[str, set[str] | None] = {}
    bad = []
    for path in files:
        for lineno, line in enumerate(path.read_text().splitlines(), 1):
            for m in DOC_REF.finditer(line):
                name = m.group(1)
                if name not in cache:
                    doc = REPO / "docs" / name
                    cache[name] = sections(doc) if doc.is_file() else None
                for number in SECTION_NUMBER.findall(m.group(2)):
                    if cache[name] is None or number not in cache[name]:
                        bad.append(f"{shown(path)}:{lineno}: docs/{name} §{number}")
    return bad


def outside_references(files: list[Path]) -> list[str]:
    """``file:line: what`` for each name of something outside the repository."""
    bad = []
    for path in files:
        for lineno, line in enumerate(path.read_text().splitlines(), 1):
            for what, pattern in OUTSIDE:
                if pattern.search(line):
                    bad.append(f"{shown(path)}:{lineno}: {what}: {line.strip()[:100]}")
            for rel in re.findall(r"(?:\.\./)+[\w./-]*", line):   # relative paths that climb
                target = (path.parent / rel).resolve()
                if not target.is_relative_to(REPO):
                    bad.append(f"{shown(path)}:{lineno}: a path outside the repository: {rel}")
    return bad


def test_every_docs_section_reference_exists():
    files = text_files()
    refs = sum(len(DOC_REF.findall(p.read_text())) for p in files)
    assert refs > 50, "the references this test guards are gone"   # the code does cite docs/model.md
    assert bad_section_references(files) == []


def test_no_file_names_anything_outside_the_repository():
    assert outside_references(text_files()) == []


@pytest.mark.parametrize("planted, finder", [
    # (pieces joined at run time, so that this file does not hold what it plants)
    ("see docs/model.md " + "§9.9 for the details\n", bad_section_references),
    ("see docs/nowhere.md " + "§1\n", bad_section_references),
    ("as in docs/model.md " + "§2, §8.1\n", bad_section_references),
    ("the notes in " + "/".join(["..", "shared", "MODEL" ".md"]) + "\n", outside_references),
    ("fixed in issue" " 12\n", outside_references),
    ("from " + "/".join(["..", "..", "..", "etc", "passwd"]) + "\n", outside_references),
], ids=["missing-section", "missing-document", "second-of-two", "outside-note", "issue-number", "climbing-path"])
def test_the_checks_fail_on_a_planted_bad_reference(tmp_path, planted, finder):
    """Each check finds the bad reference planted in a file (line 3), and passes a good one."""
    bad, good = tmp_path / "planted.md", tmp_path / "good.md"
    bad.write_text("# planted\n\n" + planted)
    good.write_text("# planted\n\nsee docs/model.md §3.5 and docs/model.md §2, §5.3; docs/ros2.md §6\n")
    assert finder([good]) == []
    found = finder([bad])
    assert found and all(f.startswith("planted.md:3:") for f in found), found

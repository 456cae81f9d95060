"""The documentation stays short, self-contained and current.

- the README stays under 1,500 words (the rest is in docs/);
- nothing in the repository points outside it (the project's spec files, a sibling folder) or at
  the tracker instead of saying what a thing means;
- every relative link in README.md and docs/*.md resolves to a file in the repository;
- the sections of docs/model.md the code cites exist;
- docs/verdict.md names every check the full validation plan is known to fail, and its stated
  pass count matches that list against the full plan's number of checks.
"""
import re
import subprocess
from pathlib import Path

from validation.known_failures import KNOWN_CHECK_COUNTS, KNOWN_FAILURES

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
VERDICT = ROOT / "docs" / "verdict.md"

FULL_PLAN_CHECKS = KNOWN_CHECK_COUNTS["full"]

# spelled in pieces so that this file does not match itself
_OUTSIDE = ("MODEL" + ".md", "CLI" + ".md", "../" + "shared", "shared/" + "spec")
_TRACKER = re.compile(r"\bissue \d+", re.IGNORECASE)
_LINK = re.compile(r"!?\[[^\]]*\]\(\s*([^)\s]+)(?:\s+\"[^\"]*\")?\s*\)")
_PASS_COUNT = re.compile(r"(\d+) of (\d+) checks pass")


def _repository_files(suffixes=(".py", ".md", ".toml")) -> list[Path]:
    """The tracked files with these suffixes (every such file below ROOT without git)."""
    if (ROOT / ".git").exists():
        out = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True).stdout
        files = [ROOT / p for p in out.decode().split("\0") if p]
    else:
        files = [p for p in ROOT.rglob("*") if not any(part.startswith(".") or part in ("build", "dist")
                                                       for part in p.relative_to(ROOT).parts)]
    return sorted(p for p in files if p.suffix in suffixes and p.is_file())


def _docs() -> list[Path]:
    return [README, *sorted((ROOT / "docs").glob("*.md"))]


def _prose(text: str) -> str:
    """Markdown without fenced code blocks and inline code spans (no links live there)."""
    text = re.sub(r"^```.*?^```", "", text, flags=re.S | re.M)
    return re.sub(r"`[^`\n]*`", "", text)


def test_readme_is_under_1500_words():
    n = len(README.read_text(encoding="utf-8").split())
    assert n < 1500, f"README.md has {n} words; move detail to docs/"


def test_nothing_points_outside_the_repository_or_at_the_tracker():
    found = []
    for p in _repository_files():
        for k, line in enumerate(p.read_text(encoding="utf-8", errors="replace").splitlines(), 1):
            hits = [s for s in _OUTSIDE if s in line] + _TRACKER.findall(line)
            if hits:
                found.append(f"{p.relative_to(ROOT)}:{k}: {', '.join(hits)}")
    assert not found, "\n".join(found)


def test_every_relative_link_in_the_docs_resolves_to_a_file():
    broken = []
    for md in _docs():
        for target in _LINK.findall(_prose(md.read_text(encoding="utf-8"))):
            if re.match(r"[a-z][a-z0-9+.-]*:", target, re.I) or target.startswith("#"):
                continue            # a URL or an anchor on the same page
            path = (md.parent / target.split("#", 1)[0]).resolve()
            if not (path.is_file() and path.is_relative_to(ROOT)):
                broken.append(f"{md.relative_to(ROOT)}: {target}")
    assert not broken, "\n".join(broken)


def test_every_cited_section_of_the_model_page_exists():
    headings = set(re.findall(r"^## (\d+)\. ", (ROOT / "docs" / "model.md").read_text(encoding="utf-8"), re.M))
    assert headings == {str(k) for k in range(1, 9)}, sorted(headings)
    cited = []
    for p in _repository_files():
        for a, b in re.findall(r"docs/model\.md §(\d+)(?:-(\d+))?", p.read_text(encoding="utf-8", errors="replace")):
            cited += [(p, n) for n in range(int(a), int(b or a) + 1)]
    missing = sorted({f"{p.relative_to(ROOT)}: §{n}" for p, n in cited if str(n) not in headings})
    assert not missing, missing


def test_docs_index_lists_every_page():
    index = (ROOT / "docs" / "README.md").read_text(encoding="utf-8")
    missing = [p.name for p in (ROOT / "docs").glob("*.md") if p.name != "README.md" and f"({p.name})" not in index]
    assert not missing, missing


def test_verdict_names_every_known_failure_of_the_full_plan():
    text = VERDICT.read_text(encoding="utf-8")
    missing = sorted(n for n in KNOWN_FAILURES["full"] if f"`{n}`" not in text)
    assert not missing, missing


def test_stated_pass_count_matches_the_known_failures():
    failing = len(KNOWN_FAILURES["full"])
    for md in (VERDICT, README):
        counts = {(int(a), int(b)) for a, b in _PASS_COUNT.findall(md.read_text(encoding="utf-8"))}
        assert counts == {(FULL_PLAN_CHECKS - failing, FULL_PLAN_CHECKS)}, (md.name, counts)
    text = VERDICT.read_text(encoding="utf-8")
    assert f"The {failing} checks that fail" in text

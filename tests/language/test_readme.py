"""The README's "What you can say" table names only verbs the parser knows, and every verb
frame of the lexicon appears in it."""

from __future__ import annotations

import re
from pathlib import Path

from marcer.language.verbs import VERBS

README = Path(__file__).resolve().parents[2] / "README.md"


def _table() -> list[tuple[list[str], str]]:
    text = README.read_text()
    section = text[text.index("### What you can say"):text.index("### Browser interface")]
    rows = [line for line in section.splitlines() if line.startswith("| ") and "---" not in line]
    out = []
    for row in rows[1:]:
        said, does = (c.strip() for c in row.strip("|").split("|"))
        said = re.sub(r"\(.*?\)", "", said)
        out.append(([p.strip() for p in said.split(",") if p.strip()], does))
    return out


def test_every_verb_in_the_readme_is_in_the_lexicon() -> None:
    known = {v.words for v in VERBS}
    for phrases, _ in _table():
        for p in phrases:
            assert p in known, f"README says {p!r}, the verb lexicon does not know it"


def test_every_frame_is_in_the_readme() -> None:
    listed = {p for phrases, _ in _table() for p in phrases}
    frames = {v.frame for v in VERBS if v.words in listed}
    assert frames == {v.frame for v in VERBS}

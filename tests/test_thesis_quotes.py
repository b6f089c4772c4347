"""Every quotation of the thesis in README.md, docs/*.md and the report is the thesis's words.

A quotation is text of two words or more in double quotes ("..." or “...”) in Markdown prose
(code blocks and `code` left out) or inside a string of a ``biped_cli/report`` module. Each
must stand in ``tests/data/thesis_passages.yaml`` (the thesis's sentences we quote, by
section), inside the cited section when a section number stands just before or after it
(``8.1: "..."``, ``"..." (10.1)``, ``"...", 10.1``), unless it is one of ``OWN_WORDS`` (our
headings and messages, quoted as such). The passages are checked against the thesis text when it is
reachable (``$BIPED_THESIS_TXT``, or ``../shared/thesis/thesis.txt`` beside the checkout).
"""

from __future__ import annotations

import ast
import os
import re
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parent.parent
PASSAGES = ROOT / "tests" / "data" / "thesis_passages.yaml"

#: quotations of our own words (headings, messages, outputs), never the thesis's
OWN_WORDS = {
    "What physics changes",  # README paragraph title
    "Execution range",  # README section
    "The walk",  # README section
    "Outline refinement",  # docs/vision.md section
    "no ball found",  # biped's message
    "not found",  # biped's verdict on a ball-free view
    "torso origin at 0.60 m, torso rolled 58 deg sideways",  # a fall reason, as printed
    "reached the ball, then fell during the kick",  # walk's message
    "wrong place",  # docs/vision.md: a detection's failure class
    "472 reference points (3 scales)",  # detect's output
    "394 scene points of the candidate region",  # detect's output
    "bottom-left corner",  # detection.json's key, described
    "does their number hold?",  # report/compare.py: the question the comparison answers
    "Token authentication is enabled but no authentication token was found",  # Ray's message
    "cannot open",  # the store's message class (README Bad input)
    "move it away",  # the store's advice for a file that is not a store
    "walking frame",  # README The free walk: the footstep planner's frame
    "torso rolled 52 / 38 deg sideways",  # docs/vision.md: fall reasons, as printed
    "Monocular ranging",  # docs/vision.md section
    "The broader ball set",  # docs/vision.md section
}

_QUOTE = re.compile(r'["“]([^"“”\n]+?)["”]')
_CITED_AFTER = re.compile(r'\s*(?:\(|,\s*)(?:thesis )?([1-9]\d?(?:\.\d+)+)')
_CITED_BEFORE = re.compile(r'(?<![\d.])([1-9]\d?(?:\.\d+)+)[^"“”\d]{0,15}$')
_HEADING = re.compile(r"^#+ .*?\*\*\s*(\d+(?:\.\d+)+)\s")


def norm(text: str) -> str:
    """Compare text, not typography: quotes, dashes, Markdown emphasis, whitespace, case."""
    for a, b in (("“", '"'), ("”", '"'), ("’", "'"), ("‘", "'"), ("**", ""), ("\\_", "_"),
                 ("\\*", "*"), ("–", "-"), ("—", "-")):
        text = text.replace(a, b)
    return re.sub(r"\s+", " ", text).strip().lower()


def _quotes_in(text: str, where: str) -> list[tuple[str, str, str | None]]:
    """(where, quotation, cited section or None) for every quotation of 2+ words in ``text``."""
    found = []
    for m in _QUOTE.finditer(text):
        quote = m.group(1)
        if len(quote.split()) < 2 or re.search(r"[<>={}]", quote):
            continue  # a term in quotes ("stay", "Partly") or markup, not a quotation
        after = _CITED_AFTER.match(text, m.end())
        before = _CITED_BEFORE.search(text[max(0, m.start() - 25):m.start()])
        section = (after or before).group(1) if (after or before) else None
        found.append((where, quote, section))
    return found


def _prose(markdown: str) -> str:
    text = re.sub(r"```.*?```", "", markdown, flags=re.S)
    return re.sub(r"\s+", " ", re.sub(r"`[^`\n]*`", "", text))


def quotations() -> list[tuple[str, str, str | None]]:
    """Every quotation in the README, docs/*.md and the report modules' strings."""
    out = []
    for path in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        out += _quotes_in(_prose(path.read_text(encoding="utf-8")), path.name)
    for path in sorted((ROOT / "biped_cli" / "report").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Constant) and isinstance(node.value, str):
                out += _quotes_in(re.sub(r"\s+", " ", node.value), f"report/{path.name}")
    return out


def passages() -> dict[str, list[str]]:
    """Section -> the thesis sentences we quote, normalised."""
    data = yaml.safe_load(PASSAGES.read_text(encoding="utf-8"))
    return {str(k): [norm(p) for p in v] for k, v in data.items()}


def _in_section(section: str, texts: dict[str, list[str]]) -> list[str]:
    """The texts of ``section`` and its subsections; an unheaded subsection (9.3.3.1) falls back
    to the nearest headed one."""
    while section not in texts and "." in section:
        section = section.rsplit(".", 1)[0]
    return [t for k, v in texts.items() if k == section or k.startswith(section + ".")
            for t in v]


def thesis_sections(text: str) -> dict[str, list[str]]:
    """The thesis text as section number -> [its text, normalised] (by its numbered headings)."""
    sections, current = {}, "front"
    for line in text.splitlines():
        m = _HEADING.match(line)
        if m:
            current = m.group(1)
        sections.setdefault(current, []).append(line)
    return {k: [norm("\n".join(v))] for k, v in sections.items()}


QUOTES = quotations()


def test_the_extractor_finds_the_quotations():
    quoted = {q for _, q, _ in QUOTES}
    assert len(QUOTES) >= 10
    assert "observed at regular interval of time to avoid a collision" in quoted
    assert ("report/walk.py", "observed at regular interval of time to avoid a collision",
            "10.1") in QUOTES
    # a made-up quotation in a cited section is caught
    assert _quotes_in('as 8.3 says: "re-localizes the ball" here', "x") == [
        ("x", "re-localizes the ball", "8.3")]
    assert not any(norm("re-localizes the ball") in t for t in _in_section("8.3", passages()))


@pytest.mark.parametrize(("where", "quote", "section"), QUOTES,
                         ids=[f"{w}:{q[:40]}" for w, q, _ in QUOTES])
def test_every_quotation_is_the_thesis(where, quote, section):
    if quote in OWN_WORDS:
        return
    texts = passages()
    pool = _in_section(section, texts) if section else [t for v in texts.values() for t in v]
    assert any(norm(quote) in t for t in pool), (
        f"{where}: \"{quote}\" is not in the thesis's "
        + (f"section {section}" if section else "text")
        + f" as far as {PASSAGES.name} knows; quote its words and add the sentence there")


def _thesis_txt() -> Path | None:
    for path in (os.environ.get("BIPED_THESIS_TXT"), ROOT.parent / "shared/thesis/thesis.txt"):
        if path and Path(path).is_file():
            return Path(path)
    return None


def test_every_passage_is_in_the_thesis_text_in_its_section():
    path = _thesis_txt()
    if path is None:
        pytest.skip("the thesis text is not reachable: set BIPED_THESIS_TXT")
    sections = thesis_sections(path.read_text(encoding="utf-8"))
    for section, texts in passages().items():
        body = _in_section(section, sections)
        assert body, f"the thesis has no section {section}"
        for passage in texts:
            assert any(passage in t for t in body), f"not in thesis section {section}: {passage}"


def test_own_words_are_still_quoted():
    """An OWN_WORDS entry nobody quotes any more goes (so the list cannot hide a thesis quote)."""
    assert OWN_WORDS <= {q for _, q, _ in QUOTES}

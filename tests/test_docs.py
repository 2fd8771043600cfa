"""The design and the reference map in docs/ cover every citation the code and notebooks make."""

import re
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
DESIGN = (REPO / "docs" / "design.md").read_text(encoding="utf-8")
REFERENCE = (REPO / "docs" / "reference.md").read_text(encoding="utf-8")
SOURCES = sorted(
    [*(REPO / "basebot_plan").rglob("*.py"), *(REPO / "notebooks").glob("*.ipynb"), REPO / "README.md"]
)


DESIGN_CITATION = r"docs/design\.md §\d+(?: and §\d+)*"


def _cited(pattern: str, *, without_design_citations: bool = False) -> dict[str, list[str]]:
    found: dict[str, list[str]] = {}
    for path in SOURCES:
        text = path.read_text(encoding="utf-8")
        if without_design_citations:
            text = re.sub(DESIGN_CITATION, "", text)
        for match in re.finditer(pattern, text):
            found.setdefault(match.group(1), []).append(path.name)
    return found


def test_every_design_citation_names_a_section_of_docs_design():
    sections = set(re.findall(r"^## (\d+)\. ", DESIGN, re.M))
    cited = {n: f for c, f in _cited(f"({DESIGN_CITATION})").items() for n in re.findall(r"§(\d+)", c)}
    assert cited, "the code cites docs/design.md"
    missing = {number: files for number, files in cited.items() if number not in sections}
    assert not missing, f"cited sections with no heading in docs/design.md: {missing}"


def test_every_reference_section_the_code_cites_is_mapped():
    headings = set(re.findall(r"^#+ §([\d.]+)", REFERENCE, re.M))
    cited = _cited(r"§(\d+(?:\.\d+)*)", without_design_citations=True)
    assert "4.8" in cited
    missing = {n: f for n, f in cited.items() if n not in headings}
    assert not missing, f"reference sections cited but not in docs/reference.md: {missing}"


def _numbers(text: str) -> set[int]:
    """``"9"`` -> {9}; ``"13-15"`` -> {13, 14, 15}."""
    first, _, last = text.partition("-")
    return set(range(int(first), int(last or first) + 1))


def test_every_equation_the_code_cites_is_in_the_equation_index():
    index = REFERENCE[REFERENCE.index("## Equation index") :]
    indexed = set().union(*(_numbers(n) for n in re.findall(r"^\| (\d+(?:-\d+)?) \|", index, re.M)))
    assert indexed == set(range(1, 39)), "the index lists eq. 1-38, the reference's numbered equations"
    cited = _cited(r"eq\. ?(\d+(?:-\d+)?)")
    missing = {n: f for n, f in cited.items() if not _numbers(n) <= indexed}
    assert not missing, f"equations cited but not in docs/reference.md's index: {missing}"


def test_the_product_does_not_point_outside_the_repository():
    for path in [*SOURCES, REPO / "docs" / "design.md", REPO / "docs" / "reference.md"]:
        assert "../shared" not in path.read_text(encoding="utf-8"), path

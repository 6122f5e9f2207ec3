"""The README's Python examples that are meant to run as they stand."""

import re
from pathlib import Path

README = Path(__file__).resolve().parents[2] / "README.md"


def _block_after(heading: str) -> str:
    text = README.read_text()
    section = text[text.index(heading) :]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_scales_example_runs(capsys):
    exec(compile(_block_after("### Scales example"), "README Scales example", "exec"), {})
    out = capsys.readouterr().out
    assert "L = 1.87e-06 m" in out and "pressure scale 2e+03 Pa" in out
    assert "after 6.68 s" in out


def test_readme_cites_the_paper_without_inventing_a_doi():
    text = README.read_text()
    citation = text[text.index("## Citation") :]
    assert "Pietz" in citation and "The role of substrate mechanics" in citation
    assert "preprint" in citation and "doi.org" not in citation.lower()
    root = README.parent
    assert (root / "CITATION.cff").is_file() and (root / "LICENSE").is_file()
    assert "BSD 3-Clause" in (root / "LICENSE").read_text()
    cff = (root / "CITATION.cff").read_text()
    assert "cff-version: 1.2.0" in cff and "type: software" in cff and "doi" not in cff.lower()

"""The README's Python session runs as written (plots on the Agg backend, in a temporary folder)."""

import os
import re

import pytest

from conftest import ROOT


def test_the_readme_python_session_runs(tmp_path, monkeypatch):
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text[text.index("\n## Python"):]
    section = section[: section.index("\n## ", 3)]
    blocks = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    assert len(blocks) == 1, "the README's Python section has one python block"
    monkeypatch.chdir(tmp_path)
    exec(compile(blocks[0], "README.md", "exec"), {"__name__": "readme"})
    assert (tmp_path / "map.csv").read_text().startswith("contact,phase,tau_total_s,tau_filtered_s")

"""vibrissa.reproduce writes the report `vibrissa reproduce` writes, file for file."""

import pathlib
import subprocess

import pytest

import vibrissa


def test_the_report_is_the_programs(tmp_path, cli):
    r = vibrissa.reproduce(tmp_path / "py", only="table2,fig9", quick=True)
    subprocess.run([cli, "reproduce", "--quick", "--only", "table2,fig9", "--out", "cli"],
                   cwd=tmp_path, check=True, capture_output=True)
    py = {p.relative_to(tmp_path / "py"): p.read_bytes()
          for p in (tmp_path / "py").rglob("*") if p.is_file()}
    cl = {p.relative_to(tmp_path / "cli"): p.read_bytes()
          for p in (tmp_path / "cli").rglob("*") if p.is_file()}
    assert sorted(py) == sorted(cl) and len(py) >= 10
    for name in py:
        assert py[name] == cl[name], name
    assert pathlib.Path(r.index).name == "index.html"
    assert r.summary == __import__("json").loads((tmp_path / "py" / "summary.json").read_text())


def test_unknown_figures_are_refused():
    with pytest.raises(ValueError, match="only"):
        vibrissa.reproduce("never-written", only=["fig99"])

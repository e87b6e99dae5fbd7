"""The README's "use it from Python" block runs as written (in tests/fixtures, where its
two images are) and prints a pose."""
import contextlib
import io
import os
import re

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")


def readme_python_block():
    text = open(os.path.join(ROOT, "README.md"), encoding="utf-8").read()
    match = re.search(r"<!-- run by python/tests/test_readme.py[^\n]*-->\n```python\n(.*?)```", text, re.S)
    assert match, "README.md: no python block after the marker naming this test"
    return match.group(1)


def test_readme_python_block_runs(monkeypatch):
    monkeypatch.chdir(os.path.join(ROOT, "tests", "fixtures"))
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(readme_python_block(), "README.md", "exec"), {})
    printed = out.getvalue()
    assert "[" in printed and len(re.findall(r"-?\d+\.\d+", printed)) >= 6 + 16 + 1, printed

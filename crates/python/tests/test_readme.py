"""The README's Python example runs as written (from the repository root)."""

from __future__ import annotations

import os
import re

from conftest import ROOT


def test_readme_python_example_runs():
    text = (ROOT / "README.md").read_text()
    section = text.split("\n## Python\n", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    assert len(blocks) == 1
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        scope: dict = {}
        exec(compile(blocks[0], "README.md (Python)", "exec"), scope)
    finally:
        os.chdir(cwd)
    assert scope["actions"].shape == (256, 3)
    assert scope["poses"].shape == (10, 4, 4) and scope["sol"]["success"].all()

"""The README's install command installs every extra the suite uses (what `.ci/run`, the
fresh-clone check, installs before `python -m pytest`), so the README's test count is what a
reader who follows it gets; and the README names each extra's tests."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def extras(line: str) -> set[str]:
    """The extras of a ``pip install -e ".[a,b]"`` line."""
    found = re.search(r'-e "\.\[([^\]]*)\]"', line)
    assert found, line
    return set(found.group(1).split(","))


def test_the_readmes_install_command_installs_what_ci_tests_with():
    readme = (ROOT / "README.md").read_text()
    block = readme.split("## Install, test, run", 1)[1].split("```bash", 1)[1].split("```", 1)[0]
    (install,) = [line for line in block.splitlines() if line.startswith("pip install")]
    (ci,) = [
        line
        for line in (ROOT / ".ci" / "run").read_text().splitlines()
        if line.startswith("python -m pip install -e")
    ]
    assert extras(install) == extras(ci)
    for extra in extras(ci) - {"dev"}:
        assert f"`{extra}` extra" in readme, f"the README does not say which tests need {extra}"

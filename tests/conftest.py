"""Markers by domain, so a developer can run the fast part alone.

``python -m pytest`` runs everything. ``python -m pytest -m "not slow and not notebook and
not speech and not baxter and not ray and not rl"`` runs the fast core. The domain markers
are given here from where a test lives (one place, no decorator to forget); ``slow`` is put
on a test by hand where it takes more than about 20 s on a 2-core machine.
"""

from pathlib import Path

import pytest

TESTS = Path(__file__).resolve().parent

# A test file's path (relative to tests/) -> the markers every test in it carries.
MARKERS_BY_PATH = {
    "systems/speech/": ("speech",),
    "systems/baxter/": ("baxter",),
    "diagrams/test_baxter": ("baxter",),
    "diagrams/test_speech_hearing.py": ("speech",),
    "models/test_baxter_model.py": ("baxter",),
    "benchmarks/test_baxter_replay.py": ("baxter",),
    "app/test_speech_commands.py": ("speech",),
    "app/test_simulate.py": ("baxter",),
    "app/test_notebooks.py": ("notebook", "slow"),
    "app/test_gym_env_rl.py": ("rl",),
    "app/test_gym_env_baxter.py": ("baxter",),
    "app/test_teach_browser.py": ("browser",),
}


def pytest_collection_modifyitems(items):
    for item in items:
        relative = Path(str(item.fspath)).resolve().relative_to(TESTS).as_posix()
        for prefix, markers in MARKERS_BY_PATH.items():
            if relative.startswith(prefix):
                for marker in markers:
                    item.add_marker(getattr(pytest.mark, marker))
        if "ray" in item.name.split("[")[0].split("_"):
            item.add_marker(pytest.mark.ray)

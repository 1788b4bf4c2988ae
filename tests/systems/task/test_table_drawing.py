"""The symbolic table drawn in Meshcat, and text panels (a textured glTF rectangle)."""

import base64
import json
import tempfile

import numpy as np
import pytest
from pydrake.geometry import Meshcat
from pydrake.math import RigidTransform

from apprentice.systems.task.meshcat_text import TextPanel, panel_gltf
from apprentice.systems.task.table_drawing import ROOT, TableScene
from apprentice.systems.task.task_model import (
    CLEAN,
    FINAL,
    START,
    STATES,
    TRANSITIONS,
    optimal_plan,
)


@pytest.fixture(scope="module")
def meshcat():
    return Meshcat()


def test_every_state_can_be_drawn_and_final_keeps_the_objects_in_place(meshcat):
    scene = TableScene(meshcat)
    for state in STATES[:-1]:
        scene.Draw(state)
        assert scene.drawn == state
    code = START
    for action in optimal_plan():
        code = TRANSITIONS[code, action]
        before = scene.drawn
        scene.Draw(STATES[code])
    assert code == FINAL and action == CLEAN
    assert (scene.drawn.hand, scene.drawn.held, scene.drawn.cup) == (
        before.hand,
        before.held,
        before.cup,
    )
    assert scene.drawn.table == "both clean"
    for path in (
        "table",
        "zones/left",
        "zones/right",
        "sponge",
        "cup",
        "hand/wrist",
        "dirt/left/0",
        "labels/home",
    ):
        assert meshcat.HasPath(f"{ROOT}/{path}"), path


def test_a_panel_is_a_valid_embedded_gltf_with_the_text_as_its_png_texture():
    gltf = panel_gltf(["episode 1, action 2", "state: hand=home"], 1.5, 0.3, 20)
    png = base64.b64decode(gltf["images"][0]["uri"].split(",", 1)[1])
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    blob = base64.b64decode(gltf["buffers"][0]["uri"].split(",", 1)[1])
    assert len(blob) == gltf["buffers"][0]["byteLength"]
    views = gltf["bufferViews"]
    assert sum(view["byteLength"] for view in views) == len(blob)
    positions = np.frombuffer(blob[: views[0]["byteLength"]], dtype=np.float32).reshape(4, 3)
    # glTF is y-up: the panel's height (0.3 m) along y, its width (1.5 m) along z, flat in x.
    assert np.ptp(positions, axis=0) == pytest.approx([0.0, 0.3, 1.5])
    json.dumps(gltf)


def test_a_panel_sends_nothing_when_the_text_is_unchanged(meshcat):
    panel = TextPanel(meshcat, "/test/panel", RigidTransform(), 1.0, 0.2)
    panel.SetText(["hello"])
    assert meshcat.HasPath("/test/panel") and panel.lines == ["hello"]
    meshcat.Delete("/test/panel")
    panel.SetText(["hello"])
    assert not meshcat.HasPath("/test/panel")
    panel.SetText(["hello", "world"])
    assert meshcat.HasPath("/test/panel")


def test_a_panel_writes_no_file(meshcat, tmp_path, monkeypatch):
    # Every temporary file or folder would be made under tmp_path; none is, and none is left.
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    panel = TextPanel(meshcat, "/test/no_file", RigidTransform(), 1.0, 0.2)
    panel.SetText(["hello"])
    panel.SetText(["hello", "again"])
    assert meshcat.HasPath("/test/no_file")
    assert list(tmp_path.iterdir()) == []
    meshcat.Delete("/test/no_file")

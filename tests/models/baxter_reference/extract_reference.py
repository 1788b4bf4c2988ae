"""Write ``reference_values.json``: facts of Rethink Robotics' published Baxter description
(``baxter_description/baxter.urdf``, BSD-3-Clause) that ``tests/models/test_baxter_model.py``
checks our own model against, so the check runs in any clone without the description.

The facts: for each arm, seeded random joint angles within the description's limits and the
pose of ``<side>_hand`` in ``base`` they give (the description's joint origins composed with
plain numpy, no Drake); each arm joint's limits; and each arm link's inertial (mass, centre of
mass, inertia about it).
Run once where the description is present (the file is not part of this repository and is never
loaded as a model):

    python tests/models/baxter_reference/extract_reference.py [PATH/TO/baxter.urdf]
"""

from __future__ import annotations

import json
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
DEFAULT_URDF = (
    HERE.parents[2] / ".." / "shared" / "reference" / "baxter_description" / "baxter.urdf"
)
OUTPUT = HERE / "reference_values.json"
ARM_JOINTS = ("s0", "s1", "e0", "e1", "w0", "w1", "w2")
ARM_LINKS = (
    "upper_shoulder",
    "lower_shoulder",
    "upper_elbow",
    "lower_elbow",
    "upper_forearm",
    "lower_forearm",
    "wrist",
    "hand",
)
SAMPLES = 20
SEED = 7


def _floats(text: str) -> list[float]:
    return [float(v) for v in text.split()]


def rpy_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """URDF's fixed-axis roll-pitch-yaw: Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr, cp, sp, cy, sy = (f(a) for a in (roll, pitch, yaw) for f in (np.cos, np.sin))
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def chain_to(root: ET.Element, end_link: str) -> list[ET.Element]:
    """The joints from ``base`` to ``end_link``, in order."""
    by_child = {joint.find("child").get("link"): joint for joint in root.findall("joint")}
    chain, link = [], end_link
    while link in by_child:
        chain.append(by_child[link])
        link = chain[-1].find("parent").get("link")
    assert link == "base", f"{end_link} does not hang from base"
    return chain[::-1]


def pose(chain: list[ET.Element], q: dict[str, float]) -> np.ndarray:
    """The 4x4 pose of the chain's last link in ``base`` for joint angles ``q``."""
    X = np.eye(4)
    for joint in chain:
        origin = joint.find("origin")
        step = np.eye(4)
        step[:3, :3] = rpy_matrix(*_floats(origin.get("rpy", "0 0 0")))
        step[:3, 3] = _floats(origin.get("xyz", "0 0 0"))
        X = X @ step
        if joint.get("type") == "revolute":
            axis = np.array(_floats(joint.find("axis").get("xyz")))
            assert np.array_equal(axis, [0, 0, 1]), joint.get("name")
            turn = np.eye(4)
            turn[:3, :3] = rpy_matrix(0.0, 0.0, q[joint.get("name")])
            X = X @ turn
    return X


def extract(urdf: Path) -> dict:
    root = ET.parse(urdf).getroot()
    joints = {joint.get("name"): joint for joint in root.findall("joint")}
    rng = np.random.default_rng(SEED)
    poses = {}
    for side in ("right", "left"):
        chain = chain_to(root, f"{side}_hand")
        names = [f"{side}_{joint}" for joint in ARM_JOINTS]
        limits = [joints[name].find("limit") for name in names]
        lower = [float(limit.get("lower")) for limit in limits]
        upper = [float(limit.get("upper")) for limit in limits]
        poses[side] = []
        for _ in range(SAMPLES):
            q = dict(zip(names, rng.uniform(lower, upper).tolist()))
            poses[side].append({"q": q, "X_base_hand": pose(chain, q).tolist()})
    limits = {}
    for side in ("right", "left"):
        for joint in ARM_JOINTS:
            name = f"{side}_{joint}"
            limits[name] = {k: float(v) for k, v in joints[name].find("limit").attrib.items()}
    inertials = {}
    for side in ("right", "left"):
        for link in ARM_LINKS:
            name = f"{side}_{link}"
            inertial = root.find(f"link[@name='{name}']/inertial")
            origin = inertial.find("origin")
            assert _floats(origin.get("rpy", "0 0 0")) == [0, 0, 0], name
            inertials[name] = {
                "mass": float(inertial.find("mass").get("value")),
                "com": _floats(origin.get("xyz")),
                "inertia": {k: float(v) for k, v in inertial.find("inertia").attrib.items()},
            }
    return {
        "source": "Rethink Robotics, baxter_description/baxter.urdf (BSD-3-Clause)",
        "written_by": "tests/models/baxter_reference/extract_reference.py",
        "poses": poses,
        "limits": limits,
        "inertials": inertials,
    }


def main(argv: list[str]) -> None:
    urdf = Path(argv[0]) if argv else DEFAULT_URDF
    OUTPUT.write_text(json.dumps(extract(urdf), indent=1) + "\n")
    print(f"wrote {OUTPUT}")


if __name__ == "__main__":
    main(sys.argv[1:])

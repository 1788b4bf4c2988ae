"""Where the Drake models of this project live, and how a parser finds them.

Every model (the Baxter, the table, the sponge, the cup) is loaded by a
``package://apprentice/...`` URL that ``models/package.xml`` resolves; nothing is fetched from
the network (``package://drake_models`` would be). ``add_baxter`` and ``add_table`` place the
robot and the table the same way in every plant that has them (the simulation, the gravity
compensation's control plant, the planner's).
"""

from pathlib import Path

import numpy as np
from pydrake.math import RigidTransform

PACKAGE_XML = Path(__file__).resolve().parent / "package.xml"
BAXTER_URL = "package://apprentice/baxter/baxter.urdf"
TABLE_URL = "package://apprentice/scene/table.sdf"
SPONGE_URL = "package://apprentice/scene/sponge.sdf"
CUP_URL = "package://apprentice/scene/cup.sdf"

SPONGE_SIZE = (0.07, 0.10, 0.04)
"""The sponge's box (x, y, z) in m, as in ``scene/sponge.sdf``."""
CUP_RADIUS, CUP_HEIGHT = 0.04, 0.10
"""The cup's cylinder in m, as in ``scene/cup.sdf``."""
GRASP_HEIGHTS = {"sponge": SPONGE_SIZE[2], "cup": CUP_HEIGHT}
"""Height of each object's grasp point (the centre of its top, its SDF frame ``grasp``) above
its model frame (the centre of its bottom)."""

SUCTION_SEAL_ANGLE = 0.2
"""The largest angle (rad, about 11 degrees) between the suction cup's axis and a face's normal
at which the lip's bellows still seal on it (the cup is on the right suction gripper in
``baxter/baxter.urdf``; its vacuum and lip radius are station settings,
``diagrams/baxter_config.py``)."""


def suction_pull(config) -> float:
    """The most force (N) a suction cup holds with: its lip's area times its vacuum
    (``config``: anything with ``suction_lip_radius`` in m and ``suction_vacuum`` in Pa, e.g.
    a BaxterStationConfig; 30 kPa on a 20 mm lip give 37.7 N)."""
    return float(np.pi * config.suction_lip_radius**2 * config.suction_vacuum)


def register_models(parser) -> None:
    """Teach a ``pydrake.multibody.parsing.Parser`` the ``package://apprentice`` URLs."""
    if not parser.package_map().Contains("apprentice"):
        parser.package_map().AddPackageXml(str(PACKAGE_XML))


def add_baxter(plant, parser):
    """Add the Baxter to ``plant`` with its ``base`` (torso) frame welded at the world origin;
    returns its model instance. ``parser`` is ``plant``'s, with ``register_models`` applied."""
    baxter = parser.AddModelsFromUrl(BAXTER_URL)[0]
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("base", baxter))
    return baxter


def add_table(plant, parser, config):
    """Add the table with its top's centre at ``config.table_center``, ``config.table_top_z``
    (``config``: a BaxterStationConfig); returns its model instance."""
    table = parser.AddModelsFromUrl(TABLE_URL)[0]
    plant.WeldFrames(
        plant.world_frame(),
        plant.GetFrameByName("table_top", table),
        RigidTransform([*config.table_center, config.table_top_z]),
    )
    return table

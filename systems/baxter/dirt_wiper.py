"""Dirt on the two table zones, wiped off where the sponge passes in contact.

The core, ``DirtField``, is a grid of small dirt cells per zone and a rule: a cell is wiped
when its centre lies under the sponge's bottom face while the sponge touches the table and lies
flat on it. ``DirtWiper`` applies the rule every ``PERIOD`` seconds of simulated time, with
"touches" read from the plant's contact results (a contact between the sponge and the table
body), reports each zone's wiped share, and shows the remaining dirt in Meshcat (recorded into
the Meshcat animation too).
"""

import numpy as np
from pydrake.common.value import Value
from pydrake.geometry import Box, Rgba
from pydrake.math import RigidTransform
from pydrake.multibody.plant import ContactResults
from pydrake.systems.framework import LeafSystem

from apprentice.models.drake_models import SPONGE_SIZE

ZONES = ("left", "right")
CONTACT_GAP = 0.002
"""Without contact results (the plain core): the sponge touches when its bottom is this close
to the table top."""
PERIOD = 0.02
DIRT_COLOR = Rgba(0.35, 0.22, 0.08, 1.0)


class DirtField:
    """Cell centres of both zones and the wiping rule (plain numpy, no Drake state)."""

    def __init__(self, config, sponge_half_extent=(SPONGE_SIZE[0] / 2, SPONGE_SIZE[1] / 2)):
        self.table_top_z = config.table_top_z
        self.cell = config.zone_size / config.dirt_cells
        offsets = (np.arange(config.dirt_cells) + 0.5) * self.cell - config.zone_size / 2
        grid = np.array([(dx, dy) for dx in offsets for dy in offsets])
        self.centers = {zone: grid + np.asarray(getattr(config, f"{zone}_zone"))
                        for zone in ZONES}
        self.half = np.asarray(sponge_half_extent)

    def fresh(self) -> dict:
        """Every cell dirty: ``{zone: bool array, True = wiped}``."""
        return {zone: np.zeros(len(c), dtype=bool) for zone, c in self.centers.items()}

    def wipe(self, wiped: dict, X_WS: RigidTransform, touching: bool | None = None) -> dict:
        """The cells wiped once the sponge (model frame at its bottom centre) is at ``X_WS``.

        ``touching``: whether the sponge is in contact with the table; None decides it from
        the height of the sponge's bottom (within ``CONTACT_GAP`` of the table top).
        """
        R = X_WS.rotation().matrix()
        p = X_WS.translation()
        if touching is None:
            touching = p[2] <= self.table_top_z + CONTACT_GAP
        if R[2, 2] < 0.98 or not touching:
            return wiped
        result = {}
        for zone, centers in self.centers.items():
            local = (centers - p[:2]) @ R[:2, :2]
            under = np.all(np.abs(local) <= self.half, axis=1)
            result[zone] = wiped[zone] | under
        return result

    @staticmethod
    def fractions(wiped: dict) -> np.ndarray:
        return np.array([wiped[zone].mean() for zone in ZONES])


class DirtWiper(LeafSystem):
    """Inputs ``body_poses`` and ``contact_results`` (the plant's); output ``wiped_fraction``
    [left, right]."""

    def __init__(self, config, sponge_body_index, table_body_index, meshcat=None):
        super().__init__()
        self.field = DirtField(config)
        self._sponge = int(sponge_body_index)
        self._pair = {int(sponge_body_index), int(table_body_index)}
        self._meshcat = meshcat
        self._shown = None
        self._poses = self.DeclareAbstractInputPort("body_poses", Value([RigidTransform()]))
        self._contacts = self.DeclareAbstractInputPort("contact_results",
                                                       Value(ContactResults()))
        self._state = self.DeclareAbstractState(Value(self.field.fresh()))
        self.DeclarePeriodicUnrestrictedUpdateEvent(PERIOD, 0.0, self._update)
        self.DeclareVectorOutputPort("wiped_fraction", 2, self._calc_fraction,
                                     prerequisites_of_calc={self.xa_ticket()})
        if meshcat is not None:
            self.DeclarePeriodicPublishEvent(PERIOD, 0.0, self._draw)
            self.DeclareForcedPublishEvent(self._draw)
            self._add_cells()

    def _add_cells(self) -> None:
        size = self.field.cell * 0.85
        for zone, centers in self.field.centers.items():
            for i, (x, y) in enumerate(centers):
                path = f"dirt/{zone}/{i}"
                self._meshcat.SetObject(path, Box(size, size, 0.002), DIRT_COLOR)
                self._meshcat.SetTransform(
                    path, RigidTransform([x, y, self.field.table_top_z + 0.0012]))

    def wiped(self, context) -> dict:
        return context.get_abstract_state(self._state).get_value()

    def reset(self, context) -> None:
        """All dirt back (a new episode)."""
        context.get_mutable_abstract_state(self._state).set_value(self.field.fresh())

    def _sponge_touches_table(self, context) -> bool:
        contacts = self._contacts.Eval(context)
        for i in range(contacts.num_point_pair_contacts()):
            info = contacts.point_pair_contact_info(i)
            if {int(info.bodyA_index()), int(info.bodyB_index())} == self._pair:
                return True
        return False

    def _update(self, context, state) -> None:
        X_WS = self._poses.Eval(context)[self._sponge]
        wiped = self.field.wipe(self.wiped(context), X_WS, self._sponge_touches_table(context))
        state.get_mutable_abstract_state(self._state).set_value(wiped)

    def _calc_fraction(self, context, output) -> None:
        output.SetFromVector(DirtField.fractions(self.wiped(context)))

    def redraw(self, context) -> None:
        """Draw every cell now (e.g. when a Meshcat recording starts, so that the animation
        holds the dirt's state at its first frame, not only its later changes)."""
        self._shown = None
        self._draw(context)

    def _draw(self, context) -> None:
        """Show or hide each cell whose state changed since the last drawing."""
        wiped = self.wiped(context)
        time = context.get_time()
        for zone in ZONES:
            for i, gone in enumerate(wiped[zone]):
                key = (zone, i)
                if self._shown is not None and self._shown.get(key) == bool(gone):
                    continue
                self._meshcat.SetProperty(f"dirt/{zone}/{i}", "visible", not bool(gone),
                                          time_in_recording=time)
        self._shown = {(zone, i): bool(g) for zone in ZONES for i, g in enumerate(wiped[zone])}

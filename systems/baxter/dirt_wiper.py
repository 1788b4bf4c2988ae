"""Dirt on the two table zones, wiped off where the sponge is pressed on them and slides.

The core, ``DirtField``, is a grid of small dirt cells per zone and a rule: a cell under the
sponge's contact patch (its bottom face, lying flat) is rubbed while the sponge presses on the
table with a normal force of at least ``wipe_force`` and slides at least ``wipe_speed``; once a
cell has been rubbed for ``wipe_time`` in all it is wiped. A sponge lying still, or hovering a
hair above the table, wipes nothing. ``DirtWiper`` applies the rule every ``dirt_period`` seconds of
simulated time, with the normal force read from the plant's contact results (the sponge-table
contacts) and the sponge's pose and velocity from the plant's state, reports each zone's wiped
share and the sponge's pressing force (``press_force``, what ``clean`` presses until), and shows
the remaining dirt in Meshcat (recorded into the Meshcat animation too).
"""

import numpy as np
from pydrake.common.value import Value
from pydrake.geometry import Box, Rgba
from pydrake.math import RigidTransform
from pydrake.multibody.plant import ContactResults
from pydrake.systems.framework import EventStatus, LeafSystem

from apprentice.models.drake_models import SPONGE_SIZE
from apprentice.systems.baxter.free_body import FreeBodyReader

ZONES = ("left", "right")
NEAR_TABLE = 0.01
"""Contact results are read only while the sponge's bottom is this close (m) to the table."""
DIRT_COLOR = Rgba(0.35, 0.22, 0.08, 1.0)


class DirtField:
    """Cell centres of both zones and the wiping rule (plain numpy, no Drake state).

    The dirt's state is ``{zone: array of seconds rubbed}``; a cell is wiped once its time
    reaches ``wipe_time``."""

    def __init__(self, config, sponge_half_extent=(SPONGE_SIZE[0] / 2, SPONGE_SIZE[1] / 2)):
        self.table_top_z = config.table_top_z
        self.cell = config.zone_size / config.dirt_cells
        offsets = (np.arange(config.dirt_cells) + 0.5) * self.cell - config.zone_size / 2
        grid = np.array([(dx, dy) for dx in offsets for dy in offsets])
        self.centers = {zone: grid + np.asarray(getattr(config, f"{zone}_zone")) for zone in ZONES}
        self.half = np.asarray(sponge_half_extent)
        self.wipe_force = config.wipe_force
        self.wipe_speed = config.wipe_speed
        self.wipe_time = config.wipe_time

    def fresh(self) -> dict:
        """Every cell dirty, rubbed for 0 s."""
        return {zone: np.zeros(len(c)) for zone, c in self.centers.items()}

    def under(self, X_WS: RigidTransform) -> dict:
        """Per zone, the cells under the bottom face of a sponge at ``X_WS`` lying flat
        (model frame at its bottom centre); none where it is tilted."""
        R = X_WS.rotation().matrix()
        if R[2, 2] < 0.98:
            return {zone: np.zeros(len(c), dtype=bool) for zone, c in self.centers.items()}
        p = X_WS.translation()
        return {
            zone: np.all(np.abs((centers - p[:2]) @ R[:2, :2]) <= self.half, axis=1)
            for zone, centers in self.centers.items()
        }

    def rub(
        self,
        rubbed: dict,
        X_WS: RigidTransform,
        normal_force: float,
        sliding_speed: float,
        duration: float,
    ) -> dict:
        """The dirt after ``duration`` s of the sponge at ``X_WS`` pressing on the table with
        ``normal_force`` (N) and sliding at ``sliding_speed`` (m/s)."""
        if normal_force < self.wipe_force or sliding_speed < self.wipe_speed:
            return rubbed
        under = self.under(X_WS)
        return {zone: rubbed[zone] + duration * under[zone] for zone in ZONES}

    def wiped(self, rubbed: dict) -> dict:
        """``{zone: bool array, True = wiped}``."""
        return {zone: seconds >= self.wipe_time - 1e-9 for zone, seconds in rubbed.items()}

    def fractions(self, rubbed: dict) -> np.ndarray:
        wiped = self.wiped(rubbed)
        return np.array([wiped[zone].mean() for zone in ZONES])


class DirtWiper(LeafSystem):
    """Inputs ``plant_state`` and ``contact_results`` (the plant's); outputs ``wiped_fraction``
    [left, right] and ``press_force`` (N, the sponge's normal force on the table now)."""

    def __init__(self, config, plant, sponge_body, table_body, meshcat=None):
        super().__init__()
        self.field = DirtField(config)
        self._period = config.dirt_period
        self._sponge = FreeBodyReader(plant, sponge_body)
        self._pair = (int(sponge_body.index()), int(table_body.index()))
        self._meshcat = meshcat
        self._shown = None
        self._state_in = self.DeclareVectorInputPort("plant_state", plant.num_multibody_states())
        self._contacts = self.DeclareAbstractInputPort("contact_results", Value(ContactResults()))
        self._state = self.DeclareAbstractState(Value(self.field.fresh()))
        self.DeclarePeriodicUnrestrictedUpdateEvent(self._period, 0.0, self._update)
        self.DeclareVectorOutputPort(
            "wiped_fraction", 2, self._calc_fraction, prerequisites_of_calc={self.xa_ticket()}
        )
        self._press_force = self.DeclareVectorOutputPort(
            "press_force",
            1,
            self._calc_press_force,
            prerequisites_of_calc={self._contacts.ticket()},
        )
        if meshcat is not None:
            self.DeclarePeriodicPublishEvent(self._period, 0.0, self._draw)
            self.DeclareForcedPublishEvent(self._draw)
            self._add_cells()

    def _add_cells(self) -> None:
        size = self.field.cell * 0.85
        for zone, centers in self.field.centers.items():
            for i, (x, y) in enumerate(centers):
                path = f"dirt/{zone}/{i}"
                self._meshcat.SetObject(path, Box(size, size, 0.002), DIRT_COLOR)
                self._meshcat.SetTransform(
                    path, RigidTransform([x, y, self.field.table_top_z + 0.0012])
                )

    def rubbed(self, context) -> dict:
        return context.get_abstract_state(self._state).get_value()

    def wiped(self, context) -> dict:
        """Which cells are wiped, ``{"left": bools, "right": bools}``."""
        return self.field.wiped(self.rubbed(context))

    def reset(self, context) -> None:
        """All dirt back (a new episode)."""
        context.get_mutable_abstract_state(self._state).set_value(self.field.fresh())

    def normal_force(self, context) -> float:
        """The sponge's normal force (N) on the table, from the plant's contact results."""
        contacts = self._contacts.Eval(context)
        sponge, table = self._pair
        total = 0.0
        for i in range(contacts.num_point_pair_contacts()):
            info = contacts.point_pair_contact_info(i)
            a, b = int(info.bodyA_index()), int(info.bodyB_index())
            if (a == sponge and b == table) or (a == table and b == sponge):
                total += abs(float(info.contact_force() @ info.point_pair().nhat_BA_W))
        return total

    def _update(self, context, state) -> EventStatus:
        """Rub the cells under a sponge pressed on the table and sliding. Most periods the
        sponge is lifted, or lies still, and the event reports that it did nothing (its
        state stays; the contact forces are not even read)."""
        x = self._state_in.Eval(context)
        sliding_speed = float(np.linalg.norm(self._sponge.velocity(x)[:2]))
        near_table = self._sponge.position(x)[2] <= self.field.table_top_z + NEAR_TABLE
        if not near_table or sliding_speed < self.field.wipe_speed:
            return EventStatus.DidNothing()
        X_WS = self._sponge.pose(x)
        before = self.rubbed(context)
        rubbed = self.field.rub(
            before, X_WS, float(self._press_force.Eval(context)[0]), sliding_speed, self._period
        )
        if rubbed is before:
            return EventStatus.DidNothing()
        state.get_mutable_abstract_state(self._state).set_value(rubbed)
        return EventStatus.Succeeded()

    def _calc_fraction(self, context, output) -> None:
        output.SetFromVector(self.field.fractions(self.rubbed(context)))

    def _calc_press_force(self, context, output) -> None:
        output.SetAtIndex(0, self.normal_force(context))

    def redraw_on_next_publish(self) -> None:
        """Draw every cell at the next publish, not only those that changed (a Meshcat
        recording starts: its first frame must hold the dirt's whole state)."""
        self._shown = None

    def _draw(self, context) -> None:
        """Show or hide each cell whose state changed since the last drawing."""
        wiped = self.wiped(context)
        time = context.get_time()
        for zone in ZONES:
            for i, gone in enumerate(wiped[zone]):
                key = (zone, i)
                if self._shown is not None and self._shown.get(key) == bool(gone):
                    continue
                self._meshcat.SetProperty(
                    f"dirt/{zone}/{i}", "visible", not bool(gone), time_in_recording=time
                )
        self._shown = {(zone, i): bool(g) for zone in ZONES for i, g in enumerate(wiped[zone])}

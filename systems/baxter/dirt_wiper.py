"""Dirt on the two table zones, wiped off where the sponge's contact patch slides under force.

The core, ``DirtField``, is a grid of small dirt cells per zone and a rule: while the sponge
presses on the table with a normal force of at least ``wipe_force`` and its contact points slip
on the table at least ``wipe_speed`` (their slip speeds weighted by their forces), the cells
under its contact patch are rubbed; once a cell has been rubbed for ``wipe_time`` in all it is
wiped. The patch is the part of the sponge's bottom face within ``SQUASH`` of the table (the
foam gives that much under a light press): all of it lying flat, a strip under the low edge when
tilted onto an edge. A sponge lying still wipes nothing however hard it is pressed (its contacts
do not slip), a hovering one nothing (no force). ``DirtWiper`` applies the rule every
``dirt_period`` seconds of simulated time with the force and slip from the plant's contact
results (the sponge-table contacts) and the face from the plant's state, reports each zone's
wiped share and the sponge's pressing force (``press_force``, what ``clean`` presses until),
and shows the remaining dirt in Meshcat (recorded into the Meshcat animation too).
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
SQUASH = 0.002
"""How far (m) the sponge's foam gives under a light press: its bottom face touches the table
wherever the face lies within this of the table top."""
REACH = 0.07
"""The farthest (m) a point of the sponge's bottom lies from its origin (the face's corner)."""


def clip_below(corners: np.ndarray, heights: np.ndarray, limit: float) -> np.ndarray:
    """The part of the planar polygon with ``corners`` (rows (x, y), in order) whose points lie
    at most ``limit`` above the table, the corners being ``heights`` above it (heights vary
    linearly over a plane): the corners of the clipped polygon, none when no part is."""
    out = []
    n = len(corners)
    for i in range(n):
        a, b = corners[i], corners[(i + 1) % n]
        ha, hb = heights[i] - limit, heights[(i + 1) % n] - limit
        if ha <= 0:
            out.append(a)
        if (ha <= 0) != (hb <= 0):
            out.append(a + (b - a) * ha / (ha - hb))
    return np.array(out).reshape(-1, 2)


def inside_polygon(polygon: np.ndarray, queries: np.ndarray) -> np.ndarray:
    """Whether each query point lies inside the convex ``polygon`` (corners in order, either
    way round); never for fewer than three corners."""
    if len(polygon) < 3:
        return np.zeros(len(queries), dtype=bool)
    edges = np.roll(polygon, -1, axis=0) - polygon
    to_query = queries[:, None, :] - polygon[None, :, :]
    cross = edges[None, :, 0] * to_query[..., 1] - edges[None, :, 1] * to_query[..., 0]
    return np.all(cross >= -1e-12, axis=1) | np.all(cross <= 1e-12, axis=1)


def outline(polygon: np.ndarray, step: float) -> np.ndarray:
    """Points every ``step`` (m) or closer along the outline of ``polygon``, corners included."""
    points = [polygon]
    for a, b in zip(polygon, np.roll(polygon, -1, axis=0)):
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / step)))
        points.append(a + np.outer(np.arange(1, n) / n, b - a))
    return np.vstack(points)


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

    def patch(self, X_WS: RigidTransform) -> np.ndarray:
        """The corners (x, y) of the sponge's contact patch for a sponge at ``X_WS`` (model
        frame at its bottom centre): the part of its bottom face within ``SQUASH`` of the
        table top, facing down; none when no part is."""
        R, p = X_WS.rotation().matrix(), X_WS.translation()
        if R[2, 2] <= 0:
            return np.zeros((0, 2))
        hx, hy = self.half
        face = np.array([(hx, hy, 0.0), (-hx, hy, 0.0), (-hx, -hy, 0.0), (hx, -hy, 0.0)])
        corners = face @ R.T + p
        return clip_below(corners[:, :2], corners[:, 2] - self.table_top_z, SQUASH)

    def under(self, X_WS: RigidTransform) -> dict:
        """Per zone, the cells under the contact patch of a sponge at ``X_WS``: those whose
        square the patch's outline crosses or whose centre it covers."""
        patch = self.patch(X_WS)
        if not len(patch):
            return {zone: np.zeros(len(c), dtype=bool) for zone, c in self.centers.items()}
        edge = outline(patch, self.cell / 4)
        under = {}
        for zone, centers in self.centers.items():
            offsets = np.abs(edge[None, :, :] - centers[:, None, :])
            crossed = np.any(np.all(offsets <= self.cell / 2, axis=2), axis=1)
            under[zone] = crossed | inside_polygon(patch, centers)
        return under

    def rub(
        self,
        rubbed: dict,
        X_WS: RigidTransform,
        normal_force: float,
        sliding_speed: float,
        duration: float,
    ) -> dict:
        """The dirt after ``duration`` s of the sponge at ``X_WS`` pressing on the table with
        ``normal_force`` (N), its contact points slipping at ``sliding_speed`` (m/s)."""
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
        self.DeclareVectorOutputPort(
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

    def contact(self, context) -> tuple:
        """The sponge's normal force (N) on the table and its contact points' slip speed
        (m/s, weighted by their normal forces), from the plant's contact results."""
        contacts = self._contacts.Eval(context)
        sponge, table = self._pair
        total = slipping = 0.0
        for i in range(contacts.num_point_pair_contacts()):
            info = contacts.point_pair_contact_info(i)
            a, b = int(info.bodyA_index()), int(info.bodyB_index())
            if (a == sponge and b == table) or (a == table and b == sponge):
                normal = abs(float(info.contact_force() @ info.point_pair().nhat_BA_W))
                total += normal
                slipping += normal * info.slip_speed()
        return total, slipping / total if total > 0 else 0.0

    def normal_force(self, context) -> float:
        """The sponge's normal force (N) on the table, from the plant's contact results."""
        return self.contact(context)[0]

    def _update(self, context, state) -> EventStatus:
        """Rub the cells under the sponge's contact patch while it presses and slips. Most
        periods the sponge is lifted, or moves too slowly for any point of it to slip fast
        enough (its origin's speed plus its angular speed times ``REACH`` bound every point's),
        and the event reports that it did nothing (the contact forces are not even read)."""
        x = self._state_in.Eval(context)
        near_table = self._sponge.position(x)[2] <= self.field.table_top_z + NEAR_TABLE
        fastest = np.linalg.norm(self._sponge.velocity(x)) + REACH * np.linalg.norm(
            self._sponge.angular_velocity(x)
        )
        if not near_table or fastest < self.field.wipe_speed:
            return EventStatus.DidNothing()
        before = self.rubbed(context)
        force, slip = self.contact(context)
        rubbed = self.field.rub(before, self._sponge.pose(x), force, slip, self._period)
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

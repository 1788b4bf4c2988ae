"""SuctionCup: the right gripper's vacuum cup, which holds an object by a weld it asks for.

The hold itself is Drake's: one weld constraint per object between the cup's lip and the
object's grasp face (``diagrams/baxter_plant.py``), off until the cup seals. A constraint's
active status and the object's mass are parameters of the plant's Context, which no system may
set, so the cup decides in two halves: its periodic publish event (every ``suction_period``)
ends ``AdvanceTo`` with a termination status when there is something to decide, and the code
that owns the Simulator calls ``apply`` (through ``BaxterStation.handle_termination``), which
seals, checks the hold, or lets go, and switches the welds to match.

Bounded as a real cup is: it seals only on a grasp face within reach and square to it, holds
while the force and moment the object's motion needs stay within vacuum times lip area (and
that times its radius), and once its seal broke seals on nothing until switched off and on.
Output ``held``: the index in ``names`` of the object held, or -1. The seal, capacity and
release rules with their figures are in docs/baxter_station.md (*Suction by Drake's weld*).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.common.value import Value
from pydrake.math import RigidTransform
from pydrake.systems.framework import EventStatus, LeafSystem

from apprentice.models.drake_models import SUCTION_SEAL_ANGLE, suction_pull
from apprentice.systems.baxter.free_body import FreeBodyReader
from apprentice.systems.baxter.vector_math import cross

GRAVITY = np.array([0.0, 0.0, -9.81])


def seal_failure(
    X_WT: RigidTransform, X_WG: RigidTransform, suction_range: float, tolerance: float
) -> str:
    """Why a cup at ``X_WT`` (z along its axis, out of the lip) cannot seal on the face whose
    frame is ``X_WG`` (origin at the face's centre, z into the object); "" when it can."""
    axis = X_WT.rotation().matrix()[:, 2]
    into_face = X_WG.rotation().matrix()[:, 2]
    offset = X_WT.translation() - X_WG.translation()
    gap = float(-offset @ into_face)  # height of the lip above the face, along its normal
    sideways = float(np.linalg.norm(offset + gap * into_face))
    angle = float(np.arccos(np.clip(axis @ into_face, -1.0, 1.0)))
    if not -0.002 <= gap <= suction_range:
        return f"the lip is {gap * 1000:.0f} mm from the face (range {suction_range * 1000:.0f} mm)"
    if sideways > tolerance:
        return f"the lip is {sideways * 1000:.0f} mm off the face's centre"
    if angle > SUCTION_SEAL_ANGLE:
        return f"the cup meets the face at {np.degrees(angle):.0f} degrees"
    return ""


def hold_demand(
    mass: float,
    I_C: np.ndarray,
    p_GC: np.ndarray,
    a_C: np.ndarray,
    w: np.ndarray,
    alpha: np.ndarray,
) -> tuple:
    """(force, moment) the cup must apply at the grasp point G of an object held by nothing
    else (all in the world frame): mass ``mass``, rotational inertia ``I_C`` about its centre
    of mass C, ``p_GC`` from G to C, C's acceleration ``a_C``, angular velocity ``w`` and
    acceleration ``alpha``. Newton: F + m g = m a_C; Euler about C: M_C = I alpha + w x I w,
    shifted to G: M_G = M_C + p_GC x F."""
    force = mass * (a_C - GRAVITY)
    moment = I_C @ alpha + cross(w, I_C @ w) + cross(p_GC, force)
    return force, moment


@dataclasses.dataclass(frozen=True)
class Grip:
    """What the cup holds (``held``: the object's index, -1 for nothing) and, while it holds,
    the object's velocity at the last check (centre of mass ``v_C``, angular ``w``, at ``time``)
    and the demand then (N, and N m about the grasp point). ``broken``: the seal broke under
    a load beyond the pull, and the cup seals on nothing until it is switched off."""

    held: int = -1
    time: float = 0.0
    v_C: tuple = (0.0, 0.0, 0.0)
    w: tuple = (0.0, 0.0, 0.0)
    force: float = 0.0
    moment: float = 0.0
    broken: bool = False


class SuctionCup(LeafSystem):
    """Inputs ``plant_state`` (the plant's full state) and ``suction_on`` (1 = on); output
    ``held``. ``apply`` carries out what its event asked for (see the module's docstring)."""

    def __init__(self, physics, X_OG: dict, config):
        """``physics``: the plant's ``BaxterPlant`` (its objects, tip and welds); ``X_OG``:
        each object's grasp frame in its body frame; ``config``: a BaxterStationConfig (the
        seal's range and tolerance, the vacuum, the lip's radius, the check's period)."""
        super().__init__()
        plant = physics.plant
        self.names = tuple(physics.bodies)
        self._physics = physics
        self._plant = plant
        self._scratch = plant.CreateDefaultContext()
        self._tip = physics.tip
        self._bodies = [physics.bodies[n] for n in self.names]
        self._readers = [FreeBodyReader(plant, body) for body in self._bodies]
        self._X_OG = [X_OG[n] for n in self.names]
        self._range, self._tolerance = config.suction_range, config.suction_tolerance
        self.pull = suction_pull(config)
        """The most force (N) the lip holds with; the most moment is this times its radius."""
        self.moment_limit = self.pull * config.suction_lip_radius
        self._state_in = self.DeclareVectorInputPort("plant_state", plant.num_multibody_states())
        self._on = self.DeclareVectorInputPort("suction_on", 1)
        self._grip = self.DeclareAbstractState(Value(Grip()))
        self.DeclarePeriodicPublishEvent(config.suction_period, 0.0, self._due)
        self.DeclareVectorOutputPort(
            "held", 1, self._calc_held, prerequisites_of_calc={self.xa_ticket()}
        )

    def grip(self, context) -> Grip:
        return context.get_abstract_state(self._grip).get_value()

    def release(self, context) -> None:
        """Let go at once (a new episode: the scene is put back); the welds follow at the
        next ``apply`` (``BaxterStation.reset`` calls it)."""
        context.get_mutable_abstract_state(self._grip).set_value(Grip())

    def _sealable(self, context) -> int:
        """The index of an object the lip can seal on now, or -1."""
        self._plant.SetPositionsAndVelocities(self._scratch, self._state_in.Eval(context))
        X_WT = self._plant.EvalBodyPoseInWorld(self._scratch, self._tip)
        for index, body in enumerate(self._bodies):
            X_WG = self._plant.EvalBodyPoseInWorld(self._scratch, body) @ self._X_OG[index]
            if not seal_failure(X_WT, X_WG, self._range, self._tolerance):
                return index
        return -1

    def _due(self, context) -> EventStatus:
        """Ask the Simulator's owner to ``apply`` when there is something to decide: holding
        (check the hold, or let go when switched off), or switched on and able to seal."""
        grip = self.grip(context)
        on = self._on.Eval(context)[0] > 0.5
        if grip.held >= 0 or (grip.broken and not on):
            return EventStatus.ReachedTermination(self, "suction: check the hold")
        if on and not grip.broken and self._sealable(context) >= 0:
            return EventStatus.ReachedTermination(self, "suction: seal")
        return EventStatus.DidNothing()

    def _motion(self, index: int, x: np.ndarray, plant_context) -> tuple:
        """Object ``index``'s centre-of-mass velocity and angular velocity (world frame), its
        mass, rotational inertia about its centre of mass (world frame), and the vector from
        its grasp point to its centre of mass, all from the plant's state ``x`` and Context."""
        reader, body = self._readers[index], self._bodies[index]
        R_WO = reader.rotation(x)
        M_OO_O = body.CalcSpatialInertiaInBodyFrame(plant_context)
        p_OC = M_OO_O.get_com()
        I_C = M_OO_O.Shift(p_OC).CalcRotationalInertia().CopyToFullMatrix3()
        w = reader.angular_velocity(x)
        v_C = reader.velocity(x) + cross(w, R_WO @ p_OC)
        p_GC = R_WO @ (p_OC - self._X_OG[index].translation())
        return v_C, w, M_OO_O.get_mass(), R_WO @ I_C @ R_WO.T, p_GC

    def apply(self, context, plant_context) -> bool:
        """Seal, check the hold or let go, on this system's ``context`` and the plant's
        ``plant_context`` (both mutable, of the root context the Simulator advances), and
        switch the welds to match. Returns whether the cup's grip changed."""
        grip = self.grip(context)
        on = self._on.Eval(context)[0] > 0.5
        x = self._state_in.Eval(context)
        time = context.get_time()
        new = grip
        if not on and (grip.held >= 0 or grip.broken):
            new = Grip()
        elif grip.held >= 0 and time > grip.time:
            v_C, w, mass, I_C, p_GC = self._motion(grip.held, x, plant_context)
            elapsed = time - grip.time
            force, moment = hold_demand(
                mass,
                I_C,
                p_GC,
                (v_C - grip.v_C) / elapsed,
                w,
                (w - grip.w) / elapsed,
            )
            force, moment = float(np.linalg.norm(force)), float(np.linalg.norm(moment))
            if force > self.pull or moment > self.moment_limit:
                new = Grip(broken=True)
            else:
                new = Grip(grip.held, time, tuple(v_C), tuple(w), force, moment)
        elif grip.held < 0 and on and not grip.broken:
            index = self._sealable(context)
            if index >= 0:
                v_C, w, mass, _, _ = self._motion(index, x, plant_context)
                new = Grip(index, time, tuple(v_C), tuple(w), mass * 9.81, 0.0)
        if new is not grip:
            context.get_mutable_abstract_state(self._grip).set_value(new)
        self.sync_welds(context, plant_context)
        return new.held != grip.held

    def sync_welds(self, context, plant_context) -> None:
        """Switch the plant's welds so that only the held object's is on."""
        held = self.grip(context).held
        self._physics.set_weld(plant_context, self.names[held] if held >= 0 else None)

    def _calc_held(self, context, output) -> None:
        output.SetAtIndex(0, self.grip(context).held)

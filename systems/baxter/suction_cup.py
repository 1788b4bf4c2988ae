"""SuctionCup: the right gripper's vacuum cup, acting on the plant through its applied forces.

Like Drake's ``examples/multibody/suction_gripper``, the cup is a force, not a constraint: its
output goes to the plant's ``applied_spatial_force`` input. It is bounded as a real cup is:

- **seal**: switched on, the cup takes hold of an object only when its lip is within
  ``suction_range`` above the object's grasp face (the face's normal gap), within
  ``suction_tolerance`` of the face's centre sideways, and its axis within
  ``SUCTION_SEAL_ANGLE`` of the face's normal. Switched on anywhere else it does nothing: it
  lifts nothing from afar and does not snap a misaligned object straight.
- **hold**: it then pulls the face onto its lip and keeps the object at the angle at which it
  met it, with a spring-damper weighted by the object's 6x6 spatial inertia about the grasp
  point (every mode shares one natural frequency; a scalar gain made the sideways mode
  unstable, SPEC 6.1) plus the object's weight. Forces on the plant are explicit in SAP, so the
  frequency times the time step stays under 0.5 (SPEC 6.1): 80 rad/s at 4 ms.
- **bound**: the force is at most the lip's area times the vacuum (``suction_cup_force_limit``,
  37.7 N; the moment at most that times the lip's radius); the reaction acts on the gripper.
- **release**: switched off, or pulled more than ``SUCTION_SEAL_STRETCH`` from the lip (the seal
  breaks), the cup lets go.

It reads the plant's state port and does its kinematics on a scratch context of its own (SPEC
6.1: reading ``body_poses`` from Python converts every transform). Output ``held``: the index
in ``names`` of the object held, or -1.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.common.value import Value
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.systems.framework import EventStatus, LeafSystem

from apprentice.models.drake_models import (
    SUCTION_CUP_RADIUS,
    SUCTION_SEAL_ANGLE,
    SUCTION_SEAL_STRETCH,
    suction_cup_force_limit,
)
from apprentice.systems.baxter.vector_math import cross, log_rotation

NATURAL_FREQUENCY = 80.0
"""rad/s of the hold's spring-damper (60-120 held within 0.2-0.6 mm at 4 ms, SPEC 6.1)."""
DAMPING_RATIO = 1.0
PERIOD = 0.012
"""How often (s) the cup checks whether it seals or lets go (a multiple of the plant's default
4 ms step, so that its events fall on plant steps)."""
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


def _spatial_inertia_matrix(M_BG_B: np.ndarray, R_WB: np.ndarray) -> np.ndarray:
    """A 6x6 spatial inertia ([w; v] order) re-expressed from frame B to W."""
    R = np.zeros((6, 6))
    R[:3, :3] = R[3:, 3:] = R_WB
    return R @ M_BG_B @ R.T


def hold_wrench(
    M: np.ndarray,
    error: np.ndarray,
    error_rate: np.ndarray,
    weight: np.ndarray,
    omega: float,
    force_limit: float,
) -> np.ndarray:
    """The cup's wrench [torque; force] on a held object about its grasp point (world frame):
    a spring-damper of natural frequency ``omega`` weighted by the object's spatial inertia
    ``M`` about that point, plus what holds up its ``weight`` wrench, scaled down as a whole
    so that the force is at most ``force_limit`` and the moment at most that times the lip's
    radius."""
    F = M @ (omega**2 * error + 2 * DAMPING_RATIO * omega * error_rate) - weight
    scale = min(
        1.0,
        force_limit / max(np.linalg.norm(F[3:]), 1e-12),
        force_limit * SUCTION_CUP_RADIUS / max(np.linalg.norm(F[:3]), 1e-12),
    )
    return F * scale


@dataclasses.dataclass(frozen=True)
class Grip:
    """What the cup holds: the object's index (-1: nothing) and the face's orientation in the
    lip's frame when it sealed."""

    held: int = -1
    R_TG: np.ndarray | None = None

    def __deepcopy__(self, memo):
        return self  # immutable (its array is never written), so a copy may share it


def _applied_force_pair(body, p_BG: np.ndarray, tip_body) -> tuple:
    """The two applied forces of a hold on ``body`` at its grasp point ``p_BG``: on the object
    and on the gripper. Each step only their forces (and the gripper's point) change; the
    output copies them, so one pair per object serves every step and every context."""
    on_object = ExternallyAppliedSpatialForce()
    on_object.body_index = body.index()
    on_object.p_BoBq_B = p_BG
    on_gripper = ExternallyAppliedSpatialForce()
    on_gripper.body_index = tip_body.index()
    return on_object, on_gripper


class SuctionCup(LeafSystem):
    """Inputs ``plant_state`` (the plant's full state) and ``suction_on`` (1 = on); outputs
    ``applied_forces`` (to the plant's applied spatial force input) and ``held``."""

    def __init__(
        self, plant, tip_body, bodies: dict, X_OG: dict, suction_range: float, tolerance: float
    ):
        """``bodies``: the objects' bodies by name; ``X_OG``: each one's grasp frame in its
        body frame; ``suction_range``, ``tolerance``: see ``seal_failure``."""
        super().__init__()
        self.names = tuple(bodies)
        self._plant = plant
        self._scratch = plant.CreateDefaultContext()
        self._tip = tip_body
        self._bodies = [bodies[n] for n in self.names]
        self._X_OG = [X_OG[n] for n in self.names]
        self._R_OG = [X.rotation().matrix() for X in self._X_OG]
        self._range, self._tolerance = suction_range, tolerance
        self._force_limit = suction_cup_force_limit()
        self._omega = min(NATURAL_FREQUENCY, 0.4 / plant.time_step())
        self._M_G = []  # each object's spatial inertia about its grasp point, in its frame
        self._weight, self._p_GCm = [], []
        self._applied = []  # per object: the force on it and the reaction on the gripper
        for body, X_OG in zip(self._bodies, self._X_OG):
            M = body.default_spatial_inertia().Shift(X_OG.translation())
            self._M_G.append(M.CopyToFullMatrix6())
            self._weight.append(body.default_mass() * GRAVITY)
            self._p_GCm.append(body.default_com() - X_OG.translation())
            self._applied.append(_applied_force_pair(body, X_OG.translation(), tip_body))
        self._state_in = self.DeclareVectorInputPort("plant_state", plant.num_multibody_states())
        self._on = self.DeclareVectorInputPort("suction_on", 1)
        self._grip = self.DeclareAbstractState(Value(Grip()))
        self.DeclarePeriodicUnrestrictedUpdateEvent(PERIOD, 0.0, self._update)
        self.DeclareAbstractOutputPort(
            "applied_forces",
            lambda: Value([ExternallyAppliedSpatialForce()]),
            self._calc_forces,
            prerequisites_of_calc={self._state_in.ticket(), self.xa_ticket()},
        )
        self.DeclareVectorOutputPort(
            "held", 1, self._calc_held, prerequisites_of_calc={self.xa_ticket()}
        )

    def grip(self, context) -> Grip:
        return context.get_abstract_state(self._grip).get_value()

    def release(self, context) -> None:
        """Let go at once (a new episode: the scene is put back)."""
        context.get_mutable_abstract_state(self._grip).set_value(Grip())

    def _kinematics(self, context):
        self._plant.SetPositionsAndVelocities(self._scratch, self._state_in.Eval(context))
        return self._scratch

    def _poses(self, scratch, index: int) -> tuple:
        """The lip's pose and the grasp face's of object ``index``, in the world."""
        X_WT = self._plant.EvalBodyPoseInWorld(scratch, self._tip)
        X_WO = self._plant.EvalBodyPoseInWorld(scratch, self._bodies[index])
        return X_WT, X_WO @ self._X_OG[index]

    def _update(self, context, state) -> EventStatus:
        """Seal or let go; most periods neither happens, and the event then writes nothing and
        reports that it did nothing."""
        grip = self.grip(context)
        on = self._on.Eval(context)[0] > 0.5
        if not on:
            if grip.held < 0:
                return EventStatus.DidNothing()
            state.get_mutable_abstract_state(self._grip).set_value(Grip())
            return EventStatus.Succeeded()
        scratch = self._kinematics(context)
        if grip.held >= 0:
            X_WT, X_WG = self._poses(scratch, grip.held)
            if np.linalg.norm(X_WG.translation() - X_WT.translation()) <= SUCTION_SEAL_STRETCH:
                return EventStatus.DidNothing()
            state.get_mutable_abstract_state(self._grip).set_value(Grip())
            return EventStatus.Succeeded()
        for index in range(len(self._bodies)):
            X_WT, X_WG = self._poses(scratch, index)
            if not seal_failure(X_WT, X_WG, self._range, self._tolerance):
                R_TG = (X_WT.rotation().inverse() @ X_WG.rotation()).matrix()
                state.get_mutable_abstract_state(self._grip).set_value(Grip(index, R_TG))
                return EventStatus.Succeeded()
        return EventStatus.DidNothing()

    def _calc_held(self, context, output) -> None:
        output.SetAtIndex(0, self.grip(context).held)

    def _calc_forces(self, context, output) -> None:
        grip = self.grip(context)
        if grip.held < 0:
            output.set_value([])
            return
        i = grip.held
        plant, scratch = self._plant, self._kinematics(context)
        # Plain 3x3 and 3-vector numpy from here: each pydrake call costs microseconds.
        X_WT = plant.EvalBodyPoseInWorld(scratch, self._tip)
        X_WO = plant.EvalBodyPoseInWorld(scratch, self._bodies[i])
        V_WT = plant.EvalBodySpatialVelocityInWorld(scratch, self._tip).get_coeffs()
        V_WO = plant.EvalBodySpatialVelocityInWorld(scratch, self._bodies[i]).get_coeffs()
        R_WT, p_WT = X_WT.rotation().matrix(), X_WT.translation()
        R_WO, p_WO = X_WO.rotation().matrix(), X_WO.translation()
        p_WG = p_WO + R_WO @ self._X_OG[i].translation()
        rotation_error = log_rotation(R_WT @ grip.R_TG @ self._R_OG[i].T @ R_WO.T)
        v_G = V_WO[3:] + cross(V_WO[:3], p_WG - p_WO)
        v_T = V_WT[3:] + cross(V_WT[:3], p_WG - p_WT)
        error = np.concatenate([rotation_error, p_WT - p_WG])
        error_rate = np.concatenate([V_WT[:3] - V_WO[:3], v_T - v_G])
        weight = self._weight[i]
        F = hold_wrench(
            _spatial_inertia_matrix(self._M_G[i], R_WO),
            error,
            error_rate,
            np.concatenate([cross(R_WO @ self._p_GCm[i], weight), weight]),
            self._omega,
            self._force_limit,
        )
        on_object, on_gripper = self._applied[i]
        on_object.F_Bq_W = SpatialForce(F[:3], F[3:])
        on_gripper.p_BoBq_B = R_WT.T @ (p_WG - p_WT)
        on_gripper.F_Bq_W = SpatialForce(-F[:3], -F[3:])
        output.set_value([on_object, on_gripper])

"""Motion planning for the Baxter's right arm: IK goals, OMPL paths, timing.

A plain-Python core (no LeafSystem): the skill executor asks it for joint trajectories inside
its event. Everything is planned on a separate, arm-only planning plant (the Baxter, the table,
and the objects added as collision shapes), so the planner never sees the simulation's state.
The left arm is parked; only the right arm's seven joints are planned.

- ``go`` motions: OMPL (RRTConnect unless configured otherwise) in the 7-D joint space, with
  Drake's ``SceneGraphCollisionChecker`` as the validity test, the held object attached to the
  gripper, OMPL's path simplification, a dense re-check of every edge of the final path, and a
  time parameterisation within the joint velocity limits.

Fine motions (approach, retreat, grasp, drop, press, wipe) are not planned here: the skill
executor commands the tip pose and ``DifferentialIK`` follows it in the loop. They are checked
here before they run (``tip_path_failure``): the joints every ``PATH_STEP`` along the straight
tip path and the clearance of every arm link from the table, the robot's other links and the
standing objects, the links that touch by design (hand, gripper and what it holds) excepted.
"""

import math
import time

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou
from pydrake.geometry import Box, Cylinder
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.planning import RobotDiagramBuilder, SceneGraphCollisionChecker
from pydrake.solvers import Solve
from pydrake.trajectories import PiecewisePolynomial

from apprentice.models.drake_models import (
    CUP_HEIGHT,
    CUP_RADIUS,
    GRASP_HEIGHTS,
    SPONGE_SIZE,
    add_baxter,
    add_table,
    register_models,
)
from apprentice.systems.baxter.vector_math import log_rotation
from apprentice.systems.errors import ApprenticeError

ARM_DOF = 7
LEFT_ARM_PARK = np.array([0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0])
"""Left-arm joints while parked: the neutral pose, its hand held out to the left of the table."""
R_TIP_DOWN = RotationMatrix(RollPitchYaw(np.pi, 0.0, 0.0))
"""Tip orientation for every task pose: z straight down, x along the base's x."""
IK_SEED = np.array([0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0])
"""A right-arm posture with the tip pointing down over the table (Rethink's kinematics put
the tip at (0.640, -0.835, 0.140) in the base frame)."""
EDGE_STEP = 0.01
"""Joint-space step (rad) of the dense re-check of a final path (Drake, in C++)."""
PATH_STEP = 0.02
"""Spacing (m) of the IK samples along a straight tip path checked for collisions."""
TOUCHING = ("right_hand", "right_suction_gripper", "right_suction_tip")
"""Links meant to touch things on a straight tip path (the gripper reaches the object it takes,
presses the held sponge on the table): the path check leaves their clearance out."""
OMPL_STEP = 0.04
"""Joint-space step (rad) at which OMPL checks motions while planning and simplifying;
coarser than ``EDGE_STEP`` for speed, which the dense re-check makes safe."""


class PlanningError(ApprenticeError, RuntimeError):
    """A goal is out of reach, or no collision-free path was found in time."""


def object_shape(name: str):
    """Collision shape of a held object and its pose in the tip frame (tip z points down)."""
    if name == "sponge":
        height = SPONGE_SIZE[2]
        return Box(*SPONGE_SIZE), RigidTransform(
            RotationMatrix(RollPitchYaw(np.pi, 0, 0)), [0, 0, height / 2]
        )
    if name == "cup":
        return Cylinder(CUP_RADIUS, CUP_HEIGHT), RigidTransform([0, 0, CUP_HEIGHT / 2])
    raise ValueError(f"unknown object {name!r}; the objects are sponge and cup")


class ArmPlanner:
    """Plans right-arm motions on an arm-only plant that mirrors the station's table."""

    def __init__(self, config):
        """``config``: a BaxterStationConfig. OMPL's random generator is per process, not in
        a Context: ``plan`` takes the seed of each plan."""
        self.config = config
        builder = RobotDiagramBuilder(time_step=0.0)
        plant = builder.plant()
        parser = builder.parser()
        register_models(parser)
        baxter = add_baxter(plant, parser)
        add_table(plant, parser, config)
        plant.Finalize()
        self.checker = SceneGraphCollisionChecker(
            model=builder.Build(),
            robot_model_instances=[baxter],
            edge_step_size=EDGE_STEP,
            env_collision_padding=0.01,
            self_collision_padding=0.005,
        )
        self.plant = self.checker.plant()
        self.diagram_context = self.checker.model().CreateDefaultContext()
        self.context = self.plant.GetMyMutableContextFromRoot(self.diagram_context)
        self.tip = self.plant.GetFrameByName("right_suction_tip")
        self.tip_body = self.plant.GetBodyByName("right_suction_tip")
        self.lower = self.plant.GetPositionLowerLimits()[:ARM_DOF]
        self.upper = self.plant.GetPositionUpperLimits()[:ARM_DOF]
        self.velocity_limits = self.plant.GetVelocityUpperLimits()[:ARM_DOF]
        self._hover_cache = {}
        self._path_cache = {}
        self._scene_key = ((), None)
        self.last_planning_time = 0.0
        """Wall time (s) of the last ``plan``: OMPL, simplification and dense re-check."""
        ou.setLogLevel(ou.LOG_WARN)

    # --- configurations ---------------------------------------------------------------
    def full_q(self, q_arm: np.ndarray) -> np.ndarray:
        """Both arms' joints from the right arm's seven (the left arm parked)."""
        return np.concatenate([q_arm, LEFT_ARM_PARK])

    def tip_pose(self, q_arm: np.ndarray) -> RigidTransform:
        self.plant.SetPositions(self.context, self.full_q(q_arm))
        return self.tip.CalcPoseInWorld(self.context)

    def spot_pose(self, xy, height: float) -> RigidTransform:
        """The tip pointing down at ``height`` above the table top over table point ``xy``."""
        return RigidTransform(R_TIP_DOWN, [xy[0], xy[1], self.config.table_top_z + height])

    def is_free(self, q_arm: np.ndarray) -> bool:
        return self.checker.CheckConfigCollisionFree(self.full_q(q_arm))

    def solve_ik(self, X_WT: RigidTransform, seed: np.ndarray = IK_SEED) -> np.ndarray:
        """Right-arm joints that put the tip at ``X_WT`` (1 mm, 0.01 rad), near ``seed``, with
        every link at least 15 mm from everything else (the added object shapes excepted)."""
        ik = InverseKinematics(self.plant, self.context, with_joint_limits=True)
        q = ik.q()
        ik.AddMinimumDistanceLowerBoundConstraint(0.015)
        p = X_WT.translation()
        ik.AddPositionConstraint(self.tip, [0, 0, 0], self.plant.world_frame(), p - 1e-3, p + 1e-3)
        ik.AddOrientationConstraint(
            self.tip, RotationMatrix(), self.plant.world_frame(), X_WT.rotation(), 0.01
        )
        prog = ik.get_mutable_prog()
        prog.AddBoundingBoxConstraint(LEFT_ARM_PARK, LEFT_ARM_PARK, q[ARM_DOF:])
        full_seed = self.full_q(seed)
        prog.AddQuadraticErrorCost(np.eye(2 * ARM_DOF), full_seed, q)
        prog.SetInitialGuess(q, full_seed)
        result = Solve(prog)
        if not result.is_success():
            raise PlanningError(f"no IK solution for the tip at {np.round(p, 3).tolist()}")
        return result.GetSolution(q)[:ARM_DOF]

    def hover_q(self, name: str, xy) -> np.ndarray:
        """The arm configuration hovering over spot ``name`` (solved once, then cached)."""
        if name not in self._hover_cache:
            q = self.solve_ik(self.spot_pose(xy, self.config.hover_height))
            if not self.is_free(q):
                raise PlanningError(
                    f"the hover pose over {name} is in collision; move "
                    f"baxter.{name} or raise baxter.hover_height"
                )
            self._hover_cache[name] = q
        return self._hover_cache[name]

    # --- the scene as the planner sees it -----------------------------------------------
    def set_held_object(self, name: str | None) -> None:
        """Attach the held object's shape to the gripper (or none)."""
        self.checker.RemoveAllAddedCollisionShapes("held")
        self._scene_key = (self._scene_key[0], name)
        if name is not None:
            shape, X_TO = object_shape(name)
            self.checker.AddCollisionShapeToBody("held", self.tip_body, shape, X_TO)

    def set_obstacles(self, objects: dict) -> None:
        """Objects standing on the table, ``{name: X_WO}`` (model frame at the bottom centre)."""
        self.checker.RemoveAllAddedCollisionShapes("objects")
        self._scene_key = (
            tuple((n, tuple(np.round(X.translation(), 2))) for n, X in sorted(objects.items())),
            self._scene_key[1],
        )
        for name, X_WO in objects.items():
            shape, _ = object_shape(name)
            # On the table the object stands upright: its centre is half its height up.
            X_WC = X_WO @ RigidTransform([0, 0, GRASP_HEIGHTS[name] / 2])
            self.checker.AddCollisionShapeToFrame("objects", self.plant.world_frame(), shape, X_WC)

    # --- straight tip paths: checked before they run ----------------------------------------
    def tip_path_failure(self, q_start: np.ndarray, poses: list) -> str:
        """Why the tip's straight path from the arm at ``q_start`` through ``poses`` (tip
        poses in the world) would collide, or "" when it is clear: the joints every
        ``PATH_STEP`` (each from the one before, ``_follow``) and, at each, the clearance of
        every arm link but ``TOUCHING`` from the world, the robot's other links and the
        objects set by ``set_obstacles`` and ``set_held_object``. Results are kept per path."""
        key = (
            tuple(np.round(q_start, 2)),
            tuple(tuple(np.round(X.GetAsMatrix34().ravel(), 3)) for X in poses),
            self._scene_key,
        )
        if key not in self._path_cache:
            self._path_cache[key] = self._check_path(q_start, poses)
        return self._path_cache[key]

    def _check_path(self, q_start: np.ndarray, poses: list) -> str:
        q, p_from = np.asarray(q_start, dtype=float), self.tip_pose(q_start).translation()
        touching = {self.plant.GetBodyByName(name).index() for name in TOUCHING}
        for X in poses:
            p_to = X.translation()
            samples = max(1, math.ceil(np.linalg.norm(p_to - p_from) / PATH_STEP))
            for k in range(1, samples + 1):
                p = p_from + (p_to - p_from) * k / samples
                q = self._follow(q, RigidTransform(X.rotation(), p))
                if q is None:
                    return f"the tip's straight path leaves the arm's reach at {np.round(p, 3)}"
                clearance = self.checker.CalcRobotClearance(self.full_q(q), 0.05)
                for robot, other, distance in zip(
                    clearance.robot_indices(), clearance.other_indices(), clearance.distances()
                ):
                    if robot in touching or distance >= 0.0:
                        continue
                    link = self.plant.get_body(robot).name()
                    hit = self._name_of(other)
                    return (
                        f"the tip's straight path would put the {link} into the {hit} at "
                        f"{np.round(p, 3).tolist()}"
                    )
            p_from = p_to
        return ""

    def _follow(self, q: np.ndarray, X_WT: RigidTransform) -> np.ndarray | None:
        """The arm's joints near ``q`` that put the tip at ``X_WT`` (0.1 mm, 1 mrad), by
        Gauss-Newton steps on the tip's Jacobian (the path is sampled finely enough for a few
        steps to do), within the joint limits; None if they do not get there."""
        world = self.plant.world_frame()
        for _ in range(8):
            self.plant.SetPositions(self.context, self.full_q(q))
            X_now = self.tip.CalcPoseInWorld(self.context)
            R_error = X_WT.rotation().matrix() @ X_now.rotation().matrix().T
            error = np.concatenate(
                [log_rotation(R_error), X_WT.translation() - X_now.translation()]
            )
            if np.linalg.norm(error[:3]) < 1e-3 and np.linalg.norm(error[3:]) < 1e-4:
                return q
            J = self.plant.CalcJacobianSpatialVelocity(
                self.context, JacobianWrtVariable.kV, self.tip, [0, 0, 0], world, world
            )[:, :ARM_DOF]
            q = np.clip(q + np.linalg.lstsq(J, error, rcond=None)[0], self.lower, self.upper)
        return None

    def _name_of(self, body_index) -> str:
        name = self.plant.get_body(body_index).name()
        return {"table_top": "table", "world": "world (table, floor or an object)"}.get(name, name)

    # --- go: OMPL in joint space ----------------------------------------------------------
    def plan(self, q_start: np.ndarray, q_goal: np.ndarray, seed: int = 1) -> np.ndarray:
        """A collision-free joint path (rows are waypoints) from ``q_start`` to ``q_goal``.

        OMPL's generator is seeded with ``seed`` (1 .. 2**31 - 1) first, so the same seed gives
        the same path (the executor derives it from the run's key and the action's step)."""
        if not 1 <= seed < 2**31:
            raise ValueError(f"OMPL seed {seed} is out of range: 1 .. 2**31 - 1 (OMPL rejects 0)")
        ou.setLogLevel(ou.LOG_NONE)  # reseeding once sampling began is logged as an error,
        ou.RNG.setSeed(int(seed))  # yet each new planner's generator follows the new seed
        ou.setLogLevel(ou.LOG_WARN)
        for label, q in (("start", q_start), ("goal", q_goal)):
            if not self.is_free(q):
                raise PlanningError(f"the {label} configuration is in collision")
        space = ob.RealVectorStateSpace(ARM_DOF)
        bounds = ob.RealVectorBounds(ARM_DOF)
        for i in range(ARM_DOF):
            bounds.setLow(i, float(self.lower[i]))
            bounds.setHigh(i, float(self.upper[i]))
        space.setBounds(bounds)
        space.setLongestValidSegmentFraction(OMPL_STEP / space.getMaximumExtent())
        setup = og.SimpleSetup(space)
        setup.setStateValidityChecker(
            lambda state: self.is_free(np.array([state[i] for i in range(ARM_DOF)]))
        )
        start, goal = space.allocState(), space.allocState()
        for i in range(ARM_DOF):
            start[i], goal[i] = float(q_start[i]), float(q_goal[i])
        setup.setStartAndGoalStates(start, goal)
        setup.setPlanner(getattr(og, self.config.planner)(setup.getSpaceInformation()))
        began = time.perf_counter()
        solved = setup.solve(self.config.planning_timeout)
        if not (solved and setup.haveExactSolutionPath()):
            self.last_planning_time = time.perf_counter() - began
            raise PlanningError(
                f"{self.config.planner} found no path within {self.config.planning_timeout} s"
            )
        setup.simplifySolution(self.config.planning_timeout)
        states = setup.getSolutionPath().getStates()
        path = np.array([[s[i] for i in range(ARM_DOF)] for s in states])
        dense_ok = all(
            self.checker.CheckEdgeCollisionFree(self.full_q(a), self.full_q(b))
            for a, b in zip(path[:-1], path[1:])
        )
        self.last_planning_time = time.perf_counter() - began
        if not dense_ok:
            raise PlanningError("the simplified path failed the dense collision re-check")
        return path

    def time_parameterize(self, path: np.ndarray) -> PiecewisePolynomial:
        """Joint trajectory through ``path``: each segment a cubic with rest at both ends.

        The smooth step 3s^2 - 2s^3 peaks at 1.5 times the mean speed, so a segment lasts
        1.5 times its largest joint travel over that joint's allowed speed.
        """
        limits = self.velocity_limits * self.config.speed_fraction
        times = [0.0]
        for a, b in zip(path[:-1], path[1:]):
            times.append(times[-1] + max(0.05, 1.5 * float(np.max(np.abs(b - a) / limits))))
        return PiecewisePolynomial.CubicHermite(np.array(times), path.T, np.zeros_like(path.T))

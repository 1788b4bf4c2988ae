"""Running a Diagram until its decision-maker says every run is done.

Drake's own way to stop a simulation on a condition is an ``EventStatus.ReachedTermination``,
which makes ``AdvanceTo`` return at once, so no run overshoots its last episode and no caller
polls in chunks. Either the decision-maker returns it from its own event (the ``Learner`` does,
so nothing else runs per step), or a Simulator monitor, called after every step, checks
``done`` and returns it.
"""

from __future__ import annotations

import typing

from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import Context, EventStatus, System


class SimulationDidNotFinish(RuntimeError):
    """The time bound passed before the runs finished: a bug (the bound covers every action)."""


def AdvanceUntilDone(
    simulator: Simulator,
    system: System,
    done: typing.Callable[[Context], bool],
    time_bound: float,
    on_step: typing.Callable[[Context], None] | None = None,
    on_termination: typing.Callable[[Context], bool] | None = None,
    ends_itself: bool = False,
) -> None:
    """Advance ``simulator`` until ``done(context of system)`` holds, at most to ``time_bound``.

    ``on_step`` (if given) sees ``system``'s context after every step, e.g. to show progress.
    ``on_termination`` (if given) is called with the root context once before the first step
    (the Baxter station puts its suction welds in order) and whenever another system ended
    ``AdvanceTo`` early (the station's RESET and suction); when it returns True (it handled
    it) the simulation goes on. ``ends_itself``: ``system`` returns ``ReachedTermination`` from its
    own event once ``done`` holds, so the monitor is installed only for ``on_step``.
    """
    # The simulator keeps one root context, so the system's subcontext is looked up once.
    context = system.GetMyContextFromRoot(simulator.get_context())

    def monitor(root_context: Context) -> EventStatus:
        if on_step is not None:
            on_step(context)
        if done(context):
            return EventStatus.ReachedTermination(system, "every run has finished its episodes")
        return EventStatus.DidNothing()

    if on_step is not None or not ends_itself:
        simulator.set_monitor(monitor)
    try:
        if on_termination is not None:
            on_termination(simulator.get_mutable_context())
        simulator.Initialize()
        if done(context):
            return
        while simulator.get_context().get_time() < time_bound and not done(context):
            simulator.AdvanceTo(time_bound)
            if on_termination is None or not on_termination(simulator.get_mutable_context()):
                break
    finally:
        simulator.clear_monitor()
    if not done(context):
        raise SimulationDidNotFinish(
            f"{system.get_name()} had not finished at t = {time_bound:g} s"
        )


def episode_time_bound(episodes: int, max_actions: int, action_time: float) -> float:
    """A time by which every run has surely finished, when no action takes longer than
    ``action_time`` (one decision period for the symbolic robot)."""
    return (episodes * (max_actions + 1) + 2) * action_time

"""``CheckWiring``: what Drake cannot check in a Diagram whose ports carry Python messages.

Drake checks that connected abstract ports hold the same C++ type, and every port here holds a
Python object, so it lets an ``Advice`` output feed a "heard" input, a table of 2 runs feed a
learner of 3, or a learner's required input stay unconnected; each fails later, inside a
calculation, with a message about numpy or attributes. Called on a built Diagram (as
``MakeCleaningDiagram`` does), this checks, for every connection into a port of the project's
messages (``messages.MESSAGES``), and in every nested Diagram:

- the output's message type is the input's;
- both carry batches of the same number of runs (a port whose model value has one run is
  taken to follow the batch it is given, as the ``AffordancePredictor``'s do; the learner
  checks those batches at its first decision);
- every such input is connected or exported;
- a learner and the system whose observation it reads do not update at the same instants
  (same period and offset: each would act on the other's output of one period before, and the
  episodes would take twice the simulated time).

Every error is a ``WiringError`` naming both systems and both ports. A Diagram built without
this check still fails at the learner's first decision, naming the learner's port.
"""

from __future__ import annotations

import math

from pydrake.systems.framework import Diagram, InputPortIndex, PortDataType

from apprentice.systems.errors import WiringError
from apprentice.systems.task.messages import MESSAGES, batch_size, unconnected_message


def CheckWiring(diagram: Diagram) -> Diagram:
    """Raise a WiringError for the first wrong connection (see the module); return ``diagram``."""
    connections = diagram.connection_map()
    exported = {
        (locator[0], int(locator[1]))
        for index in range(diagram.num_input_ports())
        for locator in diagram.GetInputPortLocators(InputPortIndex(index))
    }
    for system in diagram.GetSystems():
        for index in range(system.num_input_ports()):
            port = system.get_input_port(index)
            message = _message_type(port)
            if message is None:
                continue
            source = connections.get((system, port.get_index()))
            if source is None:
                if (system, index) not in exported:
                    raise WiringError(unconnected_message(_name(port), message))
                continue
            output = source[0].get_output_port(source[1])
            _check_connection(output, port, message)
        if isinstance(system, Diagram):
            CheckWiring(system)
    _check_update_times(diagram, connections)
    return diagram


def _message_type(port) -> type | None:
    """The project message an abstract port carries, else None."""
    if port.get_data_type() != PortDataType.kAbstractValued:
        return None
    model = port.Allocate().get_value()
    return type(model) if type(model) in MESSAGES else None


def _name(port) -> str:
    system = port.get_system()
    return f"{system.get_name()!r} ({type(system).__name__}) port {port.get_name()!r}"


def _check_connection(output, input_port, message: type) -> None:
    sent = output.Allocate().get_value()
    where = f"{_name(output)} -> {_name(input_port)}"
    if type(sent) is not message:
        raise WiringError(
            f"{where}: the output sends {type(sent).__name__} messages, the input needs "
            f"{message.__name__} (connect the output that sends them)"
        )
    sent_runs, wanted_runs = batch_size(sent), batch_size(input_port.Allocate().get_value())
    if sent_runs != wanted_runs and 1 not in (sent_runs, wanted_runs):
        raise WiringError(
            f"{where}: the output carries {sent_runs} runs, the input {wanted_runs}; build "
            f"every system of the Diagram for the same runs (the same keys)"
        )


def _check_update_times(diagram: Diagram, connections: dict) -> None:
    """A system with ``update_times`` (the ``Learner``) against the source of its
    "observation" input, when that has ``update_times`` too (the ``SymbolicTable``)."""
    for system in diagram.GetSystems():
        if not (hasattr(system, "update_times") and system.HasInputPort("observation")):
            continue
        port = system.GetInputPort("observation")
        source = connections.get((system, port.get_index()))
        if source is None or not hasattr(source[0], "update_times"):
            continue
        (period, offset), (other_period, other_offset) = (
            system.update_times,
            source[0].update_times,
        )
        if math.isclose(period, other_period) and math.isclose(
            offset % period, other_offset % period
        ):
            raise WiringError(
                f"{_name(source[0].get_output_port(source[1]))} -> {_name(port)}: both "
                f"systems update every {period:g} s at offset {offset:g} s, so each acts on "
                f"the other's output of one period before (the episodes take twice the "
                f"time); give {system.get_name()!r} another offset, e.g. {period / 2:g} s"
            )

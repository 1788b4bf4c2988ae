"""The one base class of every error this project raises on purpose.

An ``ApprenticeError`` is a problem the user can fix (a config value, a file, an output folder,
a recording): its message names the bad field, file or value and says what to do. The CLI turns
every ``ApprenticeError`` into that one line and exit status 2; anything else is a bug and keeps
its traceback. This module imports nothing so that every layer can use it.
"""


class ApprenticeError(Exception):
    """Base of every error of the project that the user can fix."""


class UsageError(ApprenticeError):
    """Bad input from the user (a command-line option, a set-up, an output folder)."""


class ParameterError(ApprenticeError, ValueError):
    """A system's or a core's parameter is out of range (the message names it and its range)."""


class WiringError(ApprenticeError, TypeError):
    """Systems are connected wrongly: a port fed the wrong message or a batch of another size,
    a required input left unconnected, or two systems whose updates collide. The message names
    the systems and the ports."""

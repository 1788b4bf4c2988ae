"""Errors the application reports to the user as one line and exit status 2."""


class UsageError(Exception):
    """Bad input from the user (a config value, a file, a set-up, an output folder).

    The message names the bad field, file or value and says what to do.
    """

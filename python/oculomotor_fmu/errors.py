"""Errors that a subcommand reports as one line on stderr with exit status 2 (no traceback)."""


class CommandError(Exception):
    """Bad input or an unusable environment found by a subcommand (e.g. an unreachable Dask
    scheduler)."""

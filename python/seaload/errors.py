"""The exceptions of seaload.

Every error of the library arrives as one of these, with the message the command line
would print and, where the input has a place, that place as attributes:

- ``SealoadError``: the base of them all;
- ``ConfigError`` (also a ``ValueError``): a configuration that cannot be run, with
  ``file``, ``line``, ``column`` and ``key`` of its first problem and every problem in
  ``problems`` (dicts with ``key``, ``line``, ``column``, ``message``); ``line`` and
  ``column`` are ``None`` for a configuration made from keyword arguments;
- ``DeckError`` (also a ``ValueError``): a deck that cannot be read, with ``file``,
  ``line``, ``column``, ``card`` and ``field`` of its first problem;
- ``MassError``: the model's mass cannot be computed, or cards that carry mass were not
  read, with ``file``;
- ``RunError``: a run stopped at a stage (``stage``); ``check_failed`` is true when the
  input was valid but a check did not pass (no still-water balance, a diverging
  simulation), false for bad input.

A run stopped by Ctrl-C raises ``KeyboardInterrupt``.
"""

from __future__ import annotations


class SealoadError(Exception):
    """Base of seaload's exceptions; ``file`` is the input it is about, when known."""

    def __init__(self, message: str, file: str | None = None, **fields):
        super().__init__(message)
        self.message = message
        self.file = file
        for key, value in fields.items():
            setattr(self, key, value)

    def __str__(self) -> str:
        return self.message


class ConfigError(SealoadError, ValueError):
    """A configuration that cannot be run (formats/run.md)."""

    def __init__(
        self,
        message: str,
        file: str | None = None,
        line: int | None = None,
        column: int | None = None,
        key: str | None = None,
        problems: list | None = None,
    ):
        super().__init__(message, file=file)
        self.line = line
        self.column = column
        self.key = key
        self.problems = problems or []


class DeckError(SealoadError, ValueError):
    """A deck (Nastran, Abaqus) that cannot be read."""

    def __init__(
        self,
        message: str,
        file: str | None = None,
        line: int | None = None,
        column: int | None = None,
        card: str | None = None,
        field: str | None = None,
    ):
        super().__init__(message, file=file)
        self.line = line
        self.column = column
        self.card = card
        self.field = field


class MassError(SealoadError):
    """The model's mass cannot be computed as read."""


class RunError(SealoadError):
    """A run that stopped at ``stage``."""

    def __init__(
        self, message: str, stage: str | None = None, check_failed: bool = False, file=None
    ):
        super().__init__(message, file=file)
        self.stage = stage
        self.check_failed = check_failed


__all__ = ["SealoadError", "ConfigError", "DeckError", "MassError", "RunError"]

"""seaload from Python: seakeeping load cases for a ship's own structural FE model.

The functions and classes here are a thin layer over the Rust library (the same code as
the ``seaload`` command line): every result is the library's, in its conventions (SI
units, the model frame, ``exp(-i omega t)``, headings as the direction the waves travel,
180 degrees head seas).

    >>> import seaload
    >>> model = seaload.read_model("ship.bdf", units="mm-t-s")
    >>> model.mass["total_kg"], model.mass["cg_m"]
    >>> config = seaload.Config.from_toml("ship.toml")
    >>> run = seaload.run(config, until="check")        # files stay in memory
    >>> run.summary["timings_s"], run.hydro.added_mass.shape
    >>> run.events[0].node_ids, run.events[0].forces   # [n], [n, 6]
    >>> seaload.check("ship.bdf", "loads.bdf")["pass"]

See python/README.md and formats/run.md.
"""

from __future__ import annotations

import os
import sys
from typing import Callable, Optional, Union

from . import errors
from ._seaload import (
    Config,
    Event,
    HydroDatabase,
    Model,
    Run,
    __version__,
    _run,
    check,
    read_hydro,
    read_model,
)
from .errors import ConfigError, DeckError, MassError, RunError, SealoadError

#: The stages of a run, in order (the values of ``until``).
STAGES = (
    "model",
    "balance",
    "mesh",
    "hydro",
    "transfer",
    "timedomain",
    "events",
    "loads",
    "check",
    "plots",
)

ProgressArg = Union[bool, None, Callable[[dict], object]]


def run(
    config: Optional[Config] = None,
    until: str = "check",
    output_dir: Union[str, os.PathLike, None] = None,
    progress: ProgressArg = True,
    *,
    overwrite: bool = False,
    cache: bool = True,
    cache_dir: Union[str, os.PathLike, None] = None,
    threads: int = 0,
) -> Run:
    """Runs the stages of ``config`` (default: the built-in frigate) up to ``until``.

    ``until`` is one of ``STAGES``; "check" stops after the equilibrium check of the
    written load decks, "plots" also draws the figures. The files (formats/run.md) go
    into ``output_dir``, made when missing (one with files in it only with
    ``overwrite=True``); with ``output_dir=None`` they stay in memory (``Run.file``) and
    nothing is written but the cache of the BEM database and the transfer (``cache``:
    ``$SEALOAD_CACHE``, else ``~/.cache/seaload``, or ``cache_dir``; ``cache=False``
    solves again).

    ``progress``: ``True`` shows a tqdm bar per stage when tqdm is installed, else a line
    per stage on stderr; ``False`` nothing; a callable receives a dict per event
    (``event`` is "stage_started", "progress", "stage_finished" or "warning", with
    ``stage``, ``message`` and, for progress, ``done``, ``total`` and ``unit``). The run
    itself does not hold the GIL; the callback is called on the calling thread.

    Ctrl-C stops the run within its stage (the BEM between frequencies, the transfer
    between batches of faces, the time domain between steps) and raises
    ``KeyboardInterrupt``; every file written so far is whole. A callback that raises
    stops the run the same way, and its exception is raised. A load case that does
    not balance is not an exception: ``Run.passed`` is False and the summary's status
    names the check.
    """
    callback = _progress_callback(progress)
    try:
        return _run(
            config,
            until=until,
            output_dir=None if output_dir is None else os.fspath(output_dir),
            overwrite=overwrite,
            callback=callback,
            cache=cache,
            cache_dir=None if cache_dir is None else os.fspath(cache_dir),
            threads=threads,
        )
    finally:
        close = getattr(callback, "close", None)
        if close is not None:
            close()


def _progress_callback(progress: ProgressArg):
    if progress is None or progress is False:
        return None
    if progress is True:
        try:
            import tqdm  # noqa: F401
        except ImportError:
            return _Lines()
        return _Bars()
    if callable(progress):
        return progress
    raise TypeError("progress: expected True, False or a callable taking a dict")


class _Lines:
    """A line per stage on stderr, as the command line prints without a terminal."""

    def __call__(self, e: dict) -> None:
        kind = e["event"]
        if kind == "stage_started":
            print(f"[{e['index']}/{e['total']}] {e['stage']}: {e['message']}", file=sys.stderr)
        elif kind == "stage_finished":
            print(f"      {e['message']} ({e['seconds']:.1f} s)", file=sys.stderr)
        elif kind == "warning":
            print(f"      warning: {e['message']}", file=sys.stderr)


class _Bars:
    """A tqdm bar per stage."""

    def __init__(self) -> None:
        from tqdm.auto import tqdm

        self._tqdm = tqdm
        self._bar = None
        self._head = ""

    def __call__(self, e: dict) -> None:
        kind = e["event"]
        if kind == "stage_started":
            self.close()
            self._head = f"[{e['index']}/{e['total']}] {e['stage']}"
            self._bar = self._tqdm(desc=self._head, total=None, leave=False)
        elif kind == "progress" and self._bar is not None:
            total = e["total"] or None
            if total != self._bar.total:
                self._bar.total = total
            self._bar.unit = f" {e['unit']}"
            self._bar.n = e["done"]
            self._bar.refresh()
        elif kind == "stage_finished":
            self.close()
            self._tqdm.write(f"{self._head}: {e['message']} ({e['seconds']:.1f} s)")
        elif kind == "warning":
            self._tqdm.write(f"      warning: {e['message']}")

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None


__all__ = [
    "Config",
    "ConfigError",
    "DeckError",
    "Event",
    "HydroDatabase",
    "MassError",
    "Model",
    "Run",
    "RunError",
    "STAGES",
    "SealoadError",
    "__version__",
    "check",
    "errors",
    "read_hydro",
    "read_model",
    "run",
]

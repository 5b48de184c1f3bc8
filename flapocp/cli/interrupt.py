"""Ctrl-C for the command line: exit 130 with one line, promptly, even inside CasADi
(which catches SIGINT in IPOPT and CVODES and reports a failed solve), and nothing half-written.
"""

from __future__ import annotations

import _thread
import contextlib
import os
import signal
import sys
import threading
from types import FrameType
from typing import Any


class _CtrlC:
    """Ctrl-C while a command runs (main thread only; the previous handler is restored after).

    CasADi catches a KeyboardInterrupt raised inside IPOPT or CVODES, reports a failed solve
    instead (with a warning on stderr), and the layers above carry on. So a Ctrl-C is remembered,
    stderr is muted (the stopping solver's messages are noise), and the KeyboardInterrupt is
    re-delivered every :attr:`RETRY_S` by a helper thread until it lands in Python code outside
    CasADi. Nothing is raised inside ``executors.shielded()`` clean-up. :meth:`check` raises if
    a Ctrl-C came at all, so a command writes and prints nothing after one even if some layer
    swallowed every delivery. Leaving the block unmutes stderr.
    """

    RETRY_S = 0.05

    def __init__(self) -> None:
        self.requested = False
        self.done = False
        self.landed = False
        self._wake = threading.Event()
        self._thread: threading.Thread | None = None
        self._previous: Any = None
        self._muted: tuple[Any, int | None] | None = None

    def __enter__(self) -> "_CtrlC":
        # a process started with Ctrl-C ignored (a background job of a script) keeps ignoring it
        if threading.current_thread() is threading.main_thread() and signal.getsignal(signal.SIGINT) is not signal.SIG_IGN:
            self._previous = signal.signal(signal.SIGINT, self._handler)
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.done = True
        self._wake.set()
        if self._thread is not None:
            self._thread.join()
        _let_pending_signals_run()  # a re-delivery still pending meets this handler, which ignores it
        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)
        self._unmute()

    def _handler(self, signum: int, frame: FrameType | None) -> None:
        from flapocp.executors import is_shielded

        if self.done or self.landed:
            return
        if not self.requested:
            self.requested = True
            self._mute()
            self._thread = threading.Thread(target=self._redeliver, name="flapocp-ctrl-c", daemon=True)
            self._thread.start()
        if not is_shielded():
            raise KeyboardInterrupt

    def _redeliver(self) -> None:
        while not self._wake.wait(self.RETRY_S):
            _thread.interrupt_main(signal.SIGINT)

    def check(self) -> None:
        """Raise KeyboardInterrupt if Ctrl-C was pressed during the command."""
        if self.requested:
            raise KeyboardInterrupt

    def passed_on(self, rows: list[dict]) -> list[dict]:
        """The rows a study reports that can be kept: all of them before a Ctrl-C; after one,
        those that succeeded (a failure then may be the interrupt, which CasADi turned into a
        failed solve). A study's progress callback is Python code between CasADi calls: the
        caller calls :meth:`check` there next, so a swallowed Ctrl-C stops the study at once."""
        return [row for row in rows if row.get("success")] if self.requested else list(rows)

    def interrupted_by(self, error: BaseException) -> bool:
        """Whether ``error`` is this Ctrl-C: a KeyboardInterrupt, or any error raised after it
        (CasADi's C code can turn the interrupt into another exception). If it is, the interrupt
        has landed where the command handles it: no more re-deliveries, which would otherwise break
        the write of what finished (the caller raises KeyboardInterrupt itself when done)."""
        if isinstance(error, KeyboardInterrupt) or self.requested:
            self.landed = True
            self._wake.set()
            return True
        return False

    def tell(self, line: str) -> None:
        """Write ``line`` to the user's stderr even while the Ctrl-C mutes it (what an
        interrupted study kept, and where)."""
        with contextlib.suppress(OSError, ValueError):
            if self._muted is not None and self._muted[1] is not None:
                os.write(self._muted[1], (line + "\n").encode())  # descriptor 2 as it was before the mute
                return
            stream = self._muted[0] if self._muted is not None else sys.stderr
            stream.write(line + "\n")
            stream.flush()

    def _mute(self) -> None:
        """Send Python's and C's stderr (descriptor 2) to /dev/null until :meth:`_unmute`."""
        with contextlib.suppress(Exception):
            sys.stderr.flush()
        try:
            saved: int | None = os.dup(2)
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, 2)
            os.close(devnull)
        except OSError:
            saved = None
        self._muted = (sys.stderr, saved)
        sys.stderr = open(os.devnull, "w", encoding="utf-8")  # noqa: SIM115 (closed by _unmute)

    def _unmute(self) -> None:
        if self._muted is None:
            return
        stream, saved = self._muted
        self._muted = None
        muted, sys.stderr = sys.stderr, stream
        muted.close()
        if saved is not None:
            os.dup2(saved, 2)
            os.close(saved)


class _Unchecked:
    """A Ctrl-C flag whose :meth:`check` never raises: the write of an interrupted command's
    partial result (the finished points or starts) must finish."""

    def check(self) -> None:
        """Never raises."""


#: the flag that lets a partial result's write finish
UNCHECKED = _Unchecked()


def _let_pending_signals_run() -> None:
    """Python runs pending signal handlers between bytecodes of the main thread; a call is one."""
    for _ in range(3):
        pass


def _stdout_to_devnull() -> None:
    """Python's recipe for SIGPIPE (docs of the ``signal`` module): point descriptor 1 at
    /dev/null, so that the interpreter's last flush of stdout cannot fail again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError, AttributeError):  # no real descriptor (a test's captured stdout)
        pass

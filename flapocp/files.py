"""Files written whole: through a temporary file and a rename (:func:`atomic_path`,
:func:`atomic_write_text`), or several landing together through a hidden folder
(:func:`staged_folder`), so that a killed or failed run never leaves half a file, nor a new
table beside an old figure. No flapocp imports: every layer may write files.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from pathlib import Path
from typing import Any, Callable, ContextManager, Iterator, Sequence


@contextlib.contextmanager
def atomic_path(path: Path, suffix: str = ".tmp") -> Iterator[Path]:
    """A temporary path beside ``path`` to write to; renamed onto ``path`` (mode 0644) when the
    block succeeds, removed when it fails, so ``path`` is never half-written."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=suffix)
    os.close(handle)
    try:
        yield Path(temp)
        os.chmod(temp, 0o644)  # mkstemp creates 0600; results are meant to be shared
        os.replace(temp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(temp)
        raise


@contextlib.contextmanager
def staged_folder(out: Path, names: Sequence[str], guard: Callable[[], ContextManager[Any]] = contextlib.nullcontext,
                  before_moving: Callable[[], None] = lambda: None) -> Iterator[Path]:
    """A hidden temporary folder inside ``out`` to write the files ``names`` (plain names, no
    folders) to, so that they land together: when the block succeeds each one written is renamed
    into ``out`` (``names[0]``, the main result, last); when the block fails nothing reaches
    ``out``. A staged file that would replace a folder (or a folder a file) stops all the moves
    before the first. The staging folder, and ``out`` if this made it and it stayed empty, are
    removed either way. ``guard`` wraps the moves and the clean-up (the command line's Ctrl-C
    shield); ``before_moving`` runs first inside it (its Ctrl-C check)."""
    nested = [name for name in names if Path(name).name != name]
    if nested:
        raise ValueError(f"staged_folder takes plain file names, not {nested}")
    out = Path(out)
    created = not out.exists()
    out.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(dir=out, prefix=".flapocp-"))
    try:
        yield stage
        with guard():
            before_moving()
            for name in names:  # a move that cannot be done is found before any is made
                staged, target = stage / name, out / name
                if staged.exists() and target.exists() and staged.is_dir() != target.is_dir():
                    raise IsADirectoryError(f"{target}: a {'folder' if target.is_dir() else 'file'} is in the way")
            for name in reversed(names):
                if (stage / name).exists():
                    if (stage / name).is_dir() and (out / name).is_dir():  # --force: the old folder goes
                        shutil.rmtree(out / name)
                    os.replace(stage / name, out / name)
    finally:
        with guard():
            shutil.rmtree(stage, ignore_errors=True)
            if created:
                with contextlib.suppress(OSError):  # only if still empty: nothing was written
                    out.rmdir()


def atomic_write_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file and a rename."""
    with atomic_path(path) as temp:
        temp.write_text(text, encoding="utf-8", newline="")

"""A disk cache of CasADi Functions compiled to C shared libraries (``solver.compile``).

:func:`compiled` takes an SX Function and returns an equivalent Function backed by a shared
library: CasADi generates the C code, the system C compiler builds it, ``ca.external`` loads
it. The library is cached under a key hashing the Function's serialized form with the CasADi
version, the compiler and its flags, so another model (modes, strips, aero model, kinematics,
collocation degree) gets its own entry and the same model re-uses it in every later process.

The cache never fails a solve: with no compiler, or when compiling or loading fails, the VM
Function is returned with a :class:`CompileFallbackWarning` (once per reason). Libraries are written atomically
(compiled to a temporary name in the cache directory, then ``os.replace``): two processes
building the same entry at once each load a complete file. Build and reuse costs are in
docs/performance.md ("Compiled interval derivatives").
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
import warnings
from pathlib import Path

import casadi as ca

#: Environment variable naming the cache directory (else ``$XDG_CACHE_HOME/flapocp``, else
#: ``~/.cache/flapocp``).
CACHE_ENV = "FLAPOCP_CACHE_DIR"
#: -O1: on the flagship's interval Hessian -O0 kept half the VM's cost and -O2 took six times
#: -O1's compile time for little more speed (docs/performance.md)
FLAGS: tuple[str, ...] = ("-O1", "-fPIC", "-shared")
#: C compilers tried in order (``shutil.which``)
COMPILERS: tuple[str, ...] = ("cc", "gcc")
#: Generated C code options: plain C, no header (the library is only loaded by ``ca.external``)
_CODEGEN_OPTIONS = {"with_header": False}

#: Functions loaded in this process, by cache key (a rebuilt NLP does not reload the library)
_loaded: dict[str, ca.Function] = {}


def cache_dir() -> Path:
    """The cache directory: ``$FLAPOCP_CACHE_DIR``, ``$XDG_CACHE_HOME/flapocp`` or ``~/.cache/flapocp``."""
    if os.environ.get(CACHE_ENV):
        return Path(os.environ[CACHE_ENV])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "flapocp"


def find_compiler() -> str | None:
    """Path of the system C compiler, or None."""
    for name in COMPILERS:
        path = shutil.which(name)
        if path:
            return path
    return None


def cache_key(fn: ca.Function, compiler: str, flags: tuple[str, ...] = FLAGS) -> str:
    """Hex digest naming ``fn``'s library: its serialized form, CasADi's version, compiler, flags."""
    digest = hashlib.sha256()
    for part in (ca.__version__, compiler, " ".join(flags), fn.serialize()):
        digest.update(part.encode())
        digest.update(b"\0")
    return digest.hexdigest()[:32]


def library_path(fn: ca.Function, key: str) -> Path:
    """Where ``fn``'s library of cache key ``key`` is cached (it may not exist yet)."""
    return cache_dir() / f"{fn.name()}-{key}.so"


def compiled(fn: ca.Function) -> ca.Function:
    """``fn`` backed by a cached compiled library, or ``fn`` itself when that is not possible."""
    compiler = find_compiler()
    if compiler is None:
        _say(f"no C compiler ({' or '.join(COMPILERS)}) on PATH")
        return fn
    try:
        key = cache_key(fn, compiler)
        if key in _loaded:
            return _loaded[key]
        path = library_path(fn, key)
        if path.exists():
            try:
                loaded = ca.external(fn.name(), str(path))
            except RuntimeError:  # a damaged entry (build never leaves a partial one): rebuild it
                loaded = _load(fn, compiler, path)
        else:
            loaded = _load(fn, compiler, path)
    except (OSError, RuntimeError, subprocess.SubprocessError) as error:
        _say(f"compiling {fn.name()} failed ({_first_line(error)})")
        return fn
    _loaded[key] = loaded
    return loaded


def _load(fn: ca.Function, compiler: str, path: Path) -> ca.Function:
    """Build ``fn``'s library at ``path`` and load it."""
    build(fn, compiler, path)
    return ca.external(fn.name(), str(path))


def build(fn: ca.Function, compiler: str, path: Path, flags: tuple[str, ...] = FLAGS) -> None:
    """Generate ``fn``'s C code and compile it to ``path``, atomically.

    The source and the library are written under temporary names in ``path``'s directory and
    the library renamed into place last, so a reader never sees a partial file (the rename is
    atomic within one file system; a process that loaded the old file keeps its mapping).
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=path.parent, prefix=".build-") as work:
        source = f"{fn.name()}.c"
        generator = ca.CodeGenerator(source, _CODEGEN_OPTIONS)
        generator.add(fn)
        generator.generate(work + os.sep)
        partial = Path(work) / path.name
        run_compiler([compiler, *flags, str(Path(work) / source), "-o", str(partial), "-lm"])
        os.replace(partial, path)


def run_compiler(command: list[str]) -> None:
    """Run the compiler (raises ``CalledProcessError`` with its first error line on failure)."""
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        raise subprocess.CalledProcessError(result.returncode, command[0], result.stdout, result.stderr)


def _first_line(error: BaseException) -> str:
    """A one-line reason: the compiler's first error line, or the exception's text."""
    detail = getattr(error, "stderr", None) or str(error) or type(error).__name__
    lines = [line for line in str(detail).splitlines() if line.strip()]
    return lines[0] if lines else type(error).__name__


class CompileFallbackWarning(RuntimeWarning):
    """``solver.compile`` could not compile: CasADi's virtual machine runs the Functions."""


def _say(reason: str) -> None:
    """Warn of a fallback (Python shows each distinct reason once; the CLI prints it as one
    ``warning:`` line on stderr)."""
    warnings.warn(f"solver.compile: {reason}; using CasADi's virtual machine", CompileFallbackWarning, stacklevel=3)

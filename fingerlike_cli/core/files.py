"""Reading input files within bounds, and writing files atomically.

:func:`read_bounded` reads a network or data file: only a regular file (a FIFO,
device or folder given as one would block or never end), at most a given
number of bytes; :func:`read_text` a data file's text (the trajectory and moment-arm
CSVs), with located errors.

The content is written to a fresh temporary file in the destination folder,
which then replaces the destination with :func:`os.replace` (atomic on POSIX
and Windows within one file system).  When anything fails, the temporary file
is removed and the destination is left as it was.  :func:`write_atomic` writes
one file (the diagram writer, :mod:`draw`); :func:`write_all` a set of files all
or none (the exports, `design`, `trajectory`).
"""

from __future__ import annotations

import os
import secrets
from pathlib import Path

from ..errors import FingerlikeError


class WriteError(FingerlikeError):
    """A file could not be written: ``path: error: cannot write …: why`` (exit code 1)."""

    def __init__(self, path, reason: str, failed: str = "cannot write the file"):
        from ..errors import Diagnostic, SourceLocation

        super().__init__(Diagnostic(SourceLocation(str(path)), f"{failed}: {reason}",
                                    code="cannot-write"))


class ReadError(OSError):
    """An input file cannot be read: ``strerror`` says why in words a user can act on."""


def read_bounded(path, limit: int) -> bytes:
    """At most ``limit + 1`` bytes of the regular file ``path`` (more means: too large).

    Opened without blocking and checked on the open descriptor, so a FIFO or device
    is refused rather than waited on, whatever the path named when it was looked at.
    Any failure is a :class:`ReadError` (an ``OSError``) with a readable ``strerror``.
    """
    import stat

    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except OSError as exc:
        raise ReadError(exc.errno, exc.strerror or str(exc)) from None
    try:
        mode = os.fstat(fd).st_mode
        if not stat.S_ISREG(mode):
            kind = ("a folder" if stat.S_ISDIR(mode) else "a FIFO (named pipe)"
                    if stat.S_ISFIFO(mode) else "a device or socket")
            raise ReadError(None, f"it is {kind}, not a regular file")
        if hasattr(os, "set_blocking"):
            os.set_blocking(fd, True)
        with os.fdopen(fd, "rb") as handle:
            fd = None
            return handle.read(limit + 1)
    except ReadError:
        raise
    except OSError as exc:
        raise ReadError(exc.errno, exc.strerror or str(exc)) from None
    finally:
        if fd is not None:
            os.close(fd)


def read_text(path, limit: int, what: str) -> str:
    """The text of the file at ``path``: at most ``limit`` bytes, UTF-8 (a BOM is dropped).

    A located :class:`~fingerlike_cli.errors.NetworkError` when it cannot be read, is
    larger, or is not UTF-8 (at the first bad byte); ``what`` names it in the messages
    (``"trajectory"``: "cannot read the trajectory file: …").
    """
    from ..errors import Diagnostic, NetworkError, SourceLocation

    def error(location, message, code):
        return NetworkError(Diagnostic(location, message, code=code))

    try:
        data = read_bounded(path, limit)
    except OSError as exc:
        raise error(SourceLocation(path), f"cannot read the {what} file: "
                    f"{exc.strerror or exc}", "unreadable") from None
    if len(data) > limit:
        raise error(SourceLocation(path), f"the {what} file is larger than "
                    f"{limit // 1_000_000} MB, the limit", "too-large")
    try:
        return data.decode("utf-8").removeprefix("\ufeff")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        col = exc.start - (data.rfind(b"\n", 0, exc.start) + 1) + 1
        raise error(SourceLocation(path, line, col), "the file is not valid UTF-8 "
                    f"(byte 0x{data[exc.start]:02x})", "not-utf8") from None


def output_folder(directory) -> Path:
    """The folder to write into, created when missing; a :class:`WriteError` if it cannot be."""
    folder = Path(directory)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise WriteError(folder, exc.strerror or str(exc), "cannot create the folder") from None
    return folder


def _staged(path: Path) -> Path:
    """A new file beside ``path`` to write into, then move onto it.

    Created exclusively, with the usual permissions (umask, unlike mkstemp's 0600), or
    with the mode of the file it will replace, so overwriting keeps a file's mode.  Its
    name, ``.NAME.XXXXXXXX.tmp``, is hidden; a process killed while writing leaves it.
    """
    import stat

    if path.is_dir():
        raise WriteError(path, "a folder of that name is in the way")
    try:
        mode = stat.S_IMODE(os.stat(path).st_mode)
    except OSError:
        mode = None
    for _ in range(100):
        tmp = path.parent / f".{path.name}.{secrets.token_hex(4)}.tmp"
        try:
            os.close(os.open(tmp, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o666))
        except FileExistsError:
            continue
        except OSError as exc:
            raise WriteError(path, exc.strerror or str(exc)) from None
        if mode is not None:
            os.chmod(tmp, mode)
        return tmp
    raise WriteError(path, "no temporary file could be made beside it")  # pragma: no cover


def write_atomic(path: Path, write) -> None:
    """Call ``write(tmp)`` on a fresh file beside ``path``, then move it into place.

    ``write`` may raise: nothing is left behind.  An :class:`OSError` becomes a
    :class:`WriteError`; other exceptions pass through unchanged.
    """
    path = Path(path)
    tmp = _staged(path)
    try:
        write(tmp)
        os.replace(tmp, path)
    except OSError as exc:
        raise WriteError(path, exc.strerror or str(exc)) from None
    finally:
        if tmp.exists():
            tmp.unlink()


def write_all(contents: dict) -> list:
    """Write every ``{path: bytes}``, all or none on any error: the paths written, in order.

    Every destination is checked, and every file written in full beside it, before
    any is moved into place; a failure up to then leaves every destination as it
    was.  Then one atomic rename per file: each file is always whole, old or new, but
    a process killed between two renames leaves some files new and some old (the C
    export makes such a pair fail to compile, see ``NAME_EXPORT_ID``).
    """
    staged = []
    try:
        for path, data in contents.items():
            path = Path(path)
            tmp = _staged(path)
            staged.append((tmp, path))
            try:
                tmp.write_bytes(data)
            except OSError as exc:
                raise WriteError(path, exc.strerror or str(exc)) from None
        for tmp, path in staged:
            try:
                os.replace(tmp, path)
            except OSError as exc:
                raise WriteError(path, exc.strerror or str(exc)) from None
    finally:
        for tmp, _ in staged:
            if tmp.exists():
                tmp.unlink()
    return [Path(p) for p in contents]

"""Writing files atomically: a file appears whole or not at all.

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

from .errors import FingerlikeError


class WriteError(FingerlikeError):
    """A file could not be written; the message names it and says why (exit code 1)."""


def output_folder(directory) -> Path:
    """The folder to write into, created when missing; a :class:`WriteError` if it cannot be."""
    folder = Path(directory)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise WriteError(f"cannot create the folder `{folder}`: {exc.strerror or exc}") from None
    return folder


def _fresh_temporary(path: Path) -> Path:
    """A new empty file beside ``path`` (created exclusively, with the usual permissions)."""
    for _ in range(100):
        tmp = path.parent / f".{path.name}.{secrets.token_hex(4)}.tmp"
        try:  # created with the usual permissions (umask), unlike mkstemp's 0600
            os.close(os.open(tmp, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o666))
            return tmp
        except FileExistsError:
            continue
        except OSError as exc:
            raise WriteError(f"cannot write `{path}`: {exc.strerror or exc}") from None
    raise WriteError(f"cannot create a temporary file beside `{path}`")  # pragma: no cover


def write_atomic(path: Path, write) -> None:
    """Call ``write(tmp)`` on a fresh file beside ``path``, then move it into place.

    ``write`` may raise: nothing is left behind.  An :class:`OSError` becomes a
    :class:`WriteError`; other exceptions pass through unchanged.
    """
    path = Path(path)
    tmp = _fresh_temporary(path)
    try:
        write(tmp)
        os.replace(tmp, path)
    except OSError as exc:
        raise WriteError(f"cannot write `{path}`: {exc.strerror or exc}") from None
    finally:
        if tmp.exists():
            tmp.unlink()


def write_all(contents: dict) -> list:
    """Write every ``{path: bytes}``, all or none: the paths written, in order.

    Every destination is checked, and every file written in full beside it, before
    any is moved into place; a failure up to then leaves every destination as it
    was.  (Only the final renames, one per file, could fail part way.)
    """
    staged = []
    try:
        for path, data in contents.items():
            path = Path(path)
            if path.is_dir():
                raise WriteError(f"cannot write `{path}`: a folder of that name is in the way")
            tmp = _fresh_temporary(path)
            staged.append((tmp, path))
            try:
                tmp.write_bytes(data)
            except OSError as exc:
                raise WriteError(f"cannot write `{path}`: {exc.strerror or exc}") from None
        for tmp, path in staged:
            try:
                os.replace(tmp, path)
            except OSError as exc:
                raise WriteError(f"cannot write `{path}`: {exc.strerror or exc}") from None
    finally:
        for tmp, _ in staged:
            if tmp.exists():
                tmp.unlink()
    return [Path(p) for p in contents]

"""Writing files atomically: a file appears whole or not at all.

:func:`write_atomic` is shared by the diagram writer (:mod:`draw`) and the
exporters (:mod:`export`).  The content is written to a fresh temporary file
in the destination folder, which then replaces the destination with
:func:`os.replace` (atomic on POSIX and Windows within one file system).  When
anything fails, the temporary file is removed and the destination is left as
it was.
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


def write_atomic(path: Path, write) -> None:
    """Call ``write(tmp)`` on a fresh file beside ``path``, then move it into place.

    ``write`` may raise: nothing is left behind.  An :class:`OSError` becomes a
    :class:`WriteError`; other exceptions pass through unchanged.
    """
    path = Path(path)
    folder = path.parent
    for _ in range(100):
        tmp = folder / f".{path.name}.{secrets.token_hex(4)}.tmp"
        try:  # created with the usual permissions (umask), unlike mkstemp's 0600
            os.close(os.open(tmp, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o666))
            break
        except FileExistsError:
            continue
        except OSError as exc:
            raise WriteError(f"cannot write `{path}`: {exc.strerror or exc}") from None
    else:  # pragma: no cover
        raise WriteError(f"cannot create a temporary file beside `{path}`")
    try:
        write(tmp)
        os.replace(tmp, path)
    except OSError as exc:
        raise WriteError(f"cannot write `{path}`: {exc.strerror or exc}") from None
    finally:
        if tmp.exists():
            tmp.unlink()


def write_text_atomic(path: Path, text: str) -> None:
    """Write ``text`` as UTF-8 (newlines as written, no translation) to ``path`` atomically."""
    write_atomic(path, lambda tmp: tmp.write_bytes(text.encode("utf-8")))

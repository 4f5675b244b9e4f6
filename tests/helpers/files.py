"""Files a test writes: :func:`write` puts a text in a file of a test's folder."""

from pathlib import Path


def write(tmp_path, text, name="net.yaml") -> Path:
    """``text`` as the UTF-8 file ``name`` in ``tmp_path``; its path."""
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path

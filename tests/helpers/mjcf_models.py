"""MJCF models for the import's tests, and how a refused import is checked.

:data:`needs_mujoco` and :data:`fifo_only` skip a test without MuJoCo or FIFOs;
:data:`TWO` is a two-joint model with a fixed and a spatial tendon (``EXTRA`` stands for
more elements), :func:`two` it with elements added or text replaced.  :func:`refused`
imports a model's text through the CLI, in a process of its own, and checks it is
refused with a located error (:func:`assert_located_error`, at :func:`position`).
"""

from __future__ import annotations

import importlib.util
import os
import re
from pathlib import Path

import pytest

from .cli_process import fingerlike

needs_mujoco = pytest.mark.skipif(importlib.util.find_spec("mujoco") is None,
                                  reason="the `mujoco` package is not installed "
                                  "(pip install '.[test]' installs it)")


fifo_only = pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")


def assert_located_error(result, where: str, message: str, output=None):
    """Exit 1, no traceback, an error at ``where`` (``file:line:col``) saying ``message``,
    and no output file."""
    assert result.returncode == 1, result.stderr
    assert "Traceback" not in result.stderr and "internal error" not in result.stderr
    errors = [line for line in result.stderr.splitlines() if ": error: " in line]
    assert any(line.startswith(f"{where}: error: ") and message in line for line in errors), \
        result.stderr
    assert all(re.match(r"[^:]+:\d+:\d+: error: ", line) for line in errors), result.stderr
    if output is not None:
        assert not Path(output).exists()


TWO = """<mujoco model="two">
  <compiler angle="radian"/>
  <worldbody>
    <site name="o" pos="-0.05 -0.01 0"/>
    <body name="b1">
      <joint name="q1" axis="0 0 1" range="-1 1"/>
      <geom type="capsule" fromto="0 0 0 0.04 0 0" size="0.005" mass="0.02"/>
      <site name="s1" pos="0.02 -0.008 0"/>
      <body name="b2" pos="0.04 0 0">
        <joint name="q2" axis="0 0 1" range="-1 1"/>
        <geom type="capsule" fromto="0 0 0 0.03 0 0" size="0.004" mass="0.01"/>
        <site name="s2" pos="0.015 -0.006 0"/>
      </body>
    </body>
  </worldbody>
  <tendon>
    <fixed name="fx"><joint joint="q1" coef="0.01"/><joint joint="q2" coef="-0.004"/></fixed>
    <spatial name="flex"><site site="o"/><site site="s1"/><site site="s2"/></spatial>
  </tendon>
  EXTRA
</mujoco>
"""


def position(text: str, needle, path) -> str:
    """``path:line:col`` of the first character of ``needle`` in ``text`` (or of the
    character at ``needle``, an index), found here."""
    at = needle if isinstance(needle, int) else text.index(needle)
    line = text.count("\n", 0, at) + 1
    return f"{path}:{line}:{at - (text.rfind(chr(10), 0, at) + 1) + 1}"


def write_model(folder, text, name="model.xml"):
    path = Path(folder) / name
    path.write_text(text)
    return path


def refused(folder, text, joints, tendons, at, message, *options):
    """Import ``text`` through the CLI: exit 1 with an error at ``at`` (a string in the
    text, or an index) saying ``message``, nothing written.  The result, for more."""
    model = write_model(folder, text)
    out = Path(folder) / "out.yaml"
    result = fingerlike("import", model, "--joints", joints, "--tendons", tendons, *options, "-o", out)
    assert_located_error(result, position(text, at, model), message, out)
    return result


def two(extra="", **replace):
    text = TWO.replace("EXTRA", extra)
    for old, new in replace.items():
        text = text.replace(old, new)
    return text

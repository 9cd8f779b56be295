"""Showing errors from user code: the traceback's last frames, and the user's own frame.

A crash deep in an agent or a world is reported by where it happened in the
*user's* code (a domain or an agent), not by the kernel frames that called it.
"""

from __future__ import annotations

import os
import sysconfig
import traceback
from pathlib import Path

_PATHS = sysconfig.get_paths()
_KERNEL = (str(Path(__file__).resolve().parent), str(Path(_PATHS["stdlib"]).resolve()))
_LIBRARIES = tuple(str(Path(_PATHS[k]).resolve()) for k in ("purelib", "platlib"))


def _resolved(filename: str) -> str:
    return filename if filename.startswith("<") else str(Path(filename).resolve())


def _user_stack(exc: BaseException) -> list[traceback.FrameSummary]:
    """Frames outside the kernel and the standard library; preferably outside
    installed libraries too (a world failing inside numpy is shown at its own call)."""
    stack = [f for f in traceback.extract_tb(exc.__traceback__)
             if not _resolved(f.filename).startswith(_KERNEL)]
    own = [f for f in stack if not _resolved(f.filename).startswith(_LIBRARIES)]
    return own or stack


def short_traceback(exc: BaseException, frames: int = 3) -> str:
    """The exception and its last ``frames`` frames outside the kernel, as text."""
    stack = [f for f in traceback.extract_tb(exc.__traceback__)
             if not _resolved(f.filename).startswith(_KERNEL)]
    lines = traceback.format_list(stack[-frames:])
    return ("Traceback (most recent call last):\n" + "".join(lines)
            + "".join(traceback.format_exception_only(type(exc), exc))).rstrip("\n")


def user_frame(exc: BaseException) -> str | None:
    """``file:line in function`` of the innermost frame in user code, if any."""
    stack = _user_stack(exc)
    if not stack:
        return None
    f = stack[-1]
    line = f" -> {f.line.strip()}" if f.line else ""
    path = f.filename
    if not path.startswith("<"):  # relative to the working directory when under it
        rel = os.path.relpath(path)
        path = path if rel.startswith("..") else rel
    return f"{path}:{f.lineno} in {f.name}{line}"

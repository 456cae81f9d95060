"""Writing outputs atomically: a temporary name in the same folder, then a rename."""
from __future__ import annotations

import os
import tempfile
from contextlib import contextmanager
from pathlib import Path

from turbine.errors import ModelInputError

__all__ = ["atomic_path", "atomic_write_text", "check_writable"]


def check_writable(path) -> Path:
    """Refuse early (exit 2) if the folder of an output file cannot be written."""
    p = Path(path)
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        raise ModelInputError(f"output {p}: folder {parent} does not exist")
    if not os.access(parent, os.W_OK):
        raise ModelInputError(f"output {p}: folder {parent} is not writable")
    return p


@contextmanager
def atomic_path(path):
    """Yield a temporary path next to `path`; rename it to `path` only if the block succeeds."""
    p = check_writable(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=p.suffix or ".tmp", dir=p.parent)
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    try:
        yield Path(tmp)
        os.replace(tmp, p)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def atomic_write_text(path, text: str) -> None:
    """Write text to path atomically (atomic_path)."""
    with atomic_path(path) as tmp:
        tmp.write_text(text)

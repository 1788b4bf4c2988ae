"""Where commands write what they make for this user when no ``--out`` is given: a per-user
cache folder, never the installed package (which may be shared, read-only, or replaced by the
next install).

On Linux this is ``$XDG_CACHE_HOME/apprentice`` when ``XDG_CACHE_HOME`` is set to an absolute
path, else ``~/.cache/apprentice`` (the XDG base-directory rule that platformdirs follows).
"""

from __future__ import annotations

import os
from pathlib import Path

APP_NAME = "apprentice"


def user_cache_dir() -> Path:
    """This user's cache folder of the project (not created here)."""
    base = os.environ.get("XDG_CACHE_HOME", "").strip()
    root = Path(base) if base and Path(base).is_absolute() else Path.home() / ".cache"
    return root / APP_NAME

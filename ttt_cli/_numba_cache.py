"""Where numba keeps ttt's compiled kernels: one folder per version of the package's source.

numba invalidates a cached function only when *its own* file changes, not when a function it calls
(in another file) does; the assembled aircraft calls physics in a dozen files, so a stale cache would
silently run old physics after an edit. Keying the cache folder by a digest of every source file
makes any change recompile everything (once), and keeps installed copies from sharing stale code.
``NUMBA_CACHE_DIR`` (if set) is the parent folder; otherwise ``$XDG_CACHE_HOME/ttt`` or ``~/.cache/ttt``.
"""
from __future__ import annotations

import hashlib
import os
import shutil
import sys
from pathlib import Path

KEEP = 3      # source versions kept side by side (others are removed)


def source_digest() -> str:
    root = Path(__file__).parent
    h = hashlib.sha256()
    for p in sorted(root.rglob("*.py")):
        h.update(str(p.relative_to(root)).encode())
        h.update(p.read_bytes())
    return h.hexdigest()[:16]


def configure() -> Path | None:
    """Point numba's cache at the folder of the current source; returns it (None if numba was
    already imported with a cache folder of its own)."""
    given = os.environ.get("NUMBA_CACHE_DIR")
    if given and Path(given).name.startswith("numba-"):
        base = str(Path(given).parent)      # set by a ttt parent process (workers, subprocess runs)
    else:
        base = given or os.path.join(os.environ.get("XDG_CACHE_HOME")
                                     or os.path.join(os.path.expanduser("~"), ".cache"), "ttt")
    folder = Path(base) / f"numba-{source_digest()}"
    os.environ["NUMBA_CACHE_DIR"] = str(folder)
    if "numba" in sys.modules:
        from numba.core import config
        config.CACHE_DIR = str(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        _prune(folder)
    except OSError:
        pass
    return folder


def _prune(current: Path) -> None:
    others = sorted((p for p in current.parent.glob("numba-*") if p != current and p.is_dir()),
                    key=lambda p: p.stat().st_mtime, reverse=True)
    for p in others[KEEP - 1:]:
        shutil.rmtree(p, ignore_errors=True)

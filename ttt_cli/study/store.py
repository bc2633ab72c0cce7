"""The case store: one SQLite file per study, written only by the parent the moment a case finishes.

A case is identified by its position in the design (``case_id``) and keyed by a hash of that
position, its inputs and the study's fingerprint (workbook values, plugin and ttt versions, sampling
settings), so a resumed sweep reuses exactly the cases of the current inputs. The store refuses,
rather than mixes, when the fingerprint it was written with differs from the current one. One lock
per output folder keeps a second sweep out while one runs.
"""
from __future__ import annotations

import json
import math
import os
import socket
import sqlite3
import sys
import time
from pathlib import Path

from ..framework.errors import InputError, Problem

SCHEMA_VERSION = 2
STATUSES = ("ok", "failed")

# The cases table, column by column; JSON columns hold text.
CASE_COLUMNS = (("case_id", "INTEGER PRIMARY KEY"), ("key", "TEXT NOT NULL"), ("status", "TEXT NOT NULL"),
                ("overrides", "TEXT NOT NULL"), ("summary", "TEXT"), ("warnings", "TEXT"), ("error", "TEXT"),
                ("traceback", "TEXT"), ("wall_s", "REAL"), ("peak_rss_mb", "REAL"), ("finished_at", "REAL"))
_NAMES = tuple(name for name, _ in CASE_COLUMNS)
_JSON = ("overrides", "summary", "warnings")
SCHEMA = f"""
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS cases ({", ".join(f"{n} {t}" for n, t in CASE_COLUMNS)});
"""


def damaged(path: Path, why: str) -> InputError:
    return InputError([Problem(f"the case store is damaged ({why}); its cases cannot be trusted. Move it away to "
                               "keep it, or run again with --restart to discard it and start over",
                               file=str(path))], "damaged case store")


class CaseStore:
    """Open (or create) a case store; a damaged file raises :class:`InputError`, never a traceback."""

    def __init__(self, path: Path, create: bool = True):
        self.path = Path(path)
        existed = self.path.exists()
        if existed and self.path.stat().st_size == 0:
            # SQLite would treat an empty file as a new database and rerun everything silently
            raise damaged(self.path, "the file is empty")
        if not existed and not create:
            raise InputError([Problem("no case store here: run the sweep first", file=str(self.path))],
                             "no case store")
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self.db = sqlite3.connect(self.path)
        except (OSError, sqlite3.Error) as exc:
            raise InputError([Problem(f"cannot open the case store: {exc}", file=str(self.path))],
                             "cannot open the case store") from None
        try:
            if existed:
                self._check()
            else:
                self.db.executescript(SCHEMA)
                self.db.execute("INSERT INTO meta VALUES ('schema_version', ?)", (json.dumps(SCHEMA_VERSION),))
                self.db.commit()
        except sqlite3.DatabaseError as exc:
            self.db.close()
            raise damaged(self.path, str(exc)) from None
        except InputError:
            self.db.close()
            raise

    def _check(self) -> None:
        ok = self.db.execute("PRAGMA quick_check").fetchone()
        if not ok or ok[0] != "ok":
            raise damaged(self.path, f"SQLite integrity check: {ok[0] if ok else 'no answer'}")
        tables = {r[0] for r in self.db.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
        if "study" in tables and "meta" not in tables:
            raise InputError([Problem("this case store was written by an earlier ttt (store format 1, keyed by "
                                      "inputs only); its cases cannot be matched to design positions. Run again "
                                      "with --restart", file=str(self.path))], "case store from an older ttt")
        if not {"meta", "cases"} <= tables:
            raise damaged(self.path, "it is not a ttt case store: tables missing")
        cols = [r[1] for r in self.db.execute("PRAGMA table_info(cases)")]
        if tuple(cols) != _NAMES:
            raise damaged(self.path, "unexpected columns in its cases table")
        version = self.get_setting("schema_version")
        if version != SCHEMA_VERSION:
            raise InputError([Problem(f"this case store has format {version!r}; this ttt reads format "
                                      f"{SCHEMA_VERSION}. Run again with --restart", file=str(self.path))],
                             "case store of another ttt version")

    def close(self):
        self.db.close()

    def get_setting(self, key: str):
        try:
            row = self.db.execute("SELECT value FROM meta WHERE key = ?", (key,)).fetchone()
            return None if row is None else json.loads(row[0])
        except (sqlite3.DatabaseError, json.JSONDecodeError) as exc:
            raise damaged(self.path, f"its study record {key!r} cannot be read: {exc}") from None

    def set_setting(self, key: str, value) -> None:
        self.db.execute("INSERT OR REPLACE INTO meta VALUES (?, ?)", (key, json.dumps(value, sort_keys=True)))
        self.db.commit()

    def status(self) -> dict[int, tuple[str, str]]:
        """{case_id: (key, status)} of the stored cases; rows that cannot be a case are a damaged store."""
        out = {}
        try:
            for i, k, st, ov in self.db.execute("SELECT case_id, key, status, overrides FROM cases"):
                if not isinstance(i, int) or st not in STATUSES or not isinstance(k, str) or \
                        not isinstance(json.loads(ov), dict):
                    raise ValueError(f"case {i!r} has status {st!r}")
                out[i] = (k, st)
        except (sqlite3.DatabaseError, TypeError, ValueError) as exc:
            raise damaged(self.path, f"its case index cannot be read: {exc}") from None
        return out

    def put(self, rec: dict) -> None:
        """Store one finished case (ok or failed), replacing an earlier record of that case, and commit."""
        row = dict(rec, finished_at=time.time())
        values = [json.dumps(row.get(n), sort_keys=True) if n in _JSON else row.get(n) for n in _NAMES]
        self.db.execute(f"INSERT OR REPLACE INTO cases ({', '.join(_NAMES)}) VALUES ({', '.join('?' * len(_NAMES))})",
                        values)
        self.db.commit()

    def discard_from(self, case_id: int) -> None:
        """Delete the cases numbered ``case_id`` and above (an optimisation whose path changed)."""
        self.db.execute("DELETE FROM cases WHERE case_id >= ?", (case_id,))
        self.db.commit()

    def records(self) -> list[dict]:
        """Every stored case, by case_id; a row that does not read back as a case is a damaged store."""
        names = [n for n in _NAMES if n != "finished_at"]
        out = []
        try:
            rows = list(self.db.execute(f"SELECT {', '.join(names)} FROM cases ORDER BY case_id"))
        except sqlite3.DatabaseError as exc:
            raise damaged(self.path, str(exc)) from None
        for row in rows:
            rec = dict(zip(names, row))
            try:
                for n in _JSON:
                    rec[n] = json.loads(rec[n]) if rec[n] else None
                _check_record(rec)
            except (ValueError, TypeError, KeyError) as exc:
                raise damaged(self.path, f"case {rec.get('case_id')!r} does not read back: {exc}") from None
            out.append(rec)
        return out


def _check_record(rec: dict) -> None:
    if not isinstance(rec["case_id"], int) or rec["case_id"] < 0:
        raise ValueError("case id is not a whole number >= 0")
    if rec["status"] not in STATUSES:
        raise ValueError(f"status {rec['status']!r}")
    if not isinstance(rec["overrides"], dict):
        raise ValueError("overrides are not a table")
    if rec["status"] == "ok":
        s = rec["summary"]
        if not (isinstance(s, dict) and isinstance(s.get("stats"), dict) and isinstance(s.get("limits"), list)):
            raise ValueError("no summary")
    for name in ("wall_s", "peak_rss_mb"):
        v = rec[name]
        if v is not None and (not isinstance(v, (int, float)) or not math.isfinite(v)):
            raise ValueError(f"{name} is {v!r}")


class StudyLock:
    """An exclusive lock on one output folder for a whole sweep (flock: released by the OS when the
    holder dies, so a killed sweep never leaves a stale lock). The folder is made on acquiring."""

    def __init__(self, out_dir: Path):
        self.out_dir = Path(out_dir)
        self.path = self.out_dir / "sweep.lock"
        self.fd: int | None = None

    def acquire(self) -> "StudyLock":
        import fcntl
        from ..io.paths import make_out_dir
        make_out_dir(self.out_dir)
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            holder = os.pread(fd, 4096, 0).decode(errors="replace").strip()
            os.close(fd)
            try:
                who = json.loads(holder)
                who = (f"process {who['pid']} on {who['host']}, started "
                       f"{time.strftime('%Y-%m-%d %H:%M:%S', time.localtime(who['since']))}: {who['command']}")
            except (ValueError, KeyError, TypeError):
                who = "another process"
            raise InputError([Problem(f"another sweep is using this folder ({who}); wait for it to finish or "
                                      "use another --out", file=str(self.out_dir))], "output folder in use") from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, json.dumps({"pid": os.getpid(), "host": socket.gethostname(), "since": time.time(),
                                  "command": " ".join(sys.argv)[:300]}).encode(), 0)
        self.fd = fd
        return self

    def release(self) -> None:
        if self.fd is not None:
            os.close(self.fd)           # closing the descriptor releases the flock
            self.fd = None

    def __enter__(self):
        return self.acquire()

    def __exit__(self, *exc):
        self.release()
        return False

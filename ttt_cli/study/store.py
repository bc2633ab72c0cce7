"""The case store: one SQLite file per study, written by the parent the moment a case finishes.

Keyed by a hash of the case's inputs and the model versions, so re-running a study skips what is
done; an interrupted sweep loses at most the cases in flight.
"""
from __future__ import annotations

import json
import sqlite3
import time
from pathlib import Path

SCHEMA = """
CREATE TABLE IF NOT EXISTS study (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS cases (
    key TEXT PRIMARY KEY, case_id INTEGER NOT NULL, status TEXT NOT NULL, overrides TEXT NOT NULL,
    metrics TEXT, limits TEXT, error TEXT, traceback TEXT, wall_s REAL, finished_at REAL,
    peak_rss_mb REAL
);
"""
# columns added after the first release: (name, SQL type), added to older stores when opened
_ADDED_COLUMNS = (("peak_rss_mb", "REAL"),)
_COLUMNS = ("key", "case_id", "status", "overrides", "metrics", "limits", "error", "traceback", "wall_s",
            "finished_at", "peak_rss_mb")


class CaseStore:
    def __init__(self, path: Path):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.db = sqlite3.connect(self.path)
        self.db.executescript(SCHEMA)
        have = {row[1] for row in self.db.execute("PRAGMA table_info(cases)")}
        for name, sql_type in _ADDED_COLUMNS:
            if name not in have:
                self.db.execute(f"ALTER TABLE cases ADD COLUMN {name} {sql_type}")
        self.db.commit()

    def close(self):
        self.db.close()

    def get_setting(self, key: str):
        row = self.db.execute("SELECT value FROM study WHERE key = ?", (key,)).fetchone()
        return None if row is None else json.loads(row[0])

    def set_setting(self, key: str, value) -> None:
        self.db.execute("INSERT OR REPLACE INTO study VALUES (?, ?)", (key, json.dumps(value, sort_keys=True)))
        self.db.commit()

    def status(self) -> dict[str, str]:
        return dict(self.db.execute("SELECT key, status FROM cases"))

    def put(self, rec: dict) -> None:
        """Store one finished case (ok or failed) and commit at once."""
        self.db.execute(
            f"INSERT OR REPLACE INTO cases ({', '.join(_COLUMNS)}) VALUES ({', '.join('?' * len(_COLUMNS))})",
            (rec["key"], rec["case_id"], rec["status"], json.dumps(rec["overrides"], sort_keys=True),
             json.dumps(rec.get("metrics")), json.dumps(rec.get("limits")), rec.get("error"),
             rec.get("traceback"), rec.get("wall_s"), time.time(), rec.get("peak_rss_mb")))
        self.db.commit()

    def records(self) -> list[dict]:
        cur = self.db.execute("SELECT key, case_id, status, overrides, metrics, limits, error, traceback, wall_s, "
                              "peak_rss_mb FROM cases ORDER BY case_id")
        out = []
        for key, cid, status, ov, me, li, err, tb, wall, rss in cur:
            out.append({"key": key, "case_id": cid, "status": status, "overrides": json.loads(ov),
                        "metrics": json.loads(me) if me else None, "limits": json.loads(li) if li else None,
                        "error": err, "traceback": tb, "wall_s": wall, "peak_rss_mb": rss})
        return out

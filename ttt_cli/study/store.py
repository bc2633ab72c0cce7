"""The case store: one SQLite file per study, written by the parent the moment a case finishes.

Keyed by a hash of the case's inputs and the model versions, so re-running a study skips what is
done; an interrupted sweep loses at most the cases in flight.
"""
from __future__ import annotations

import json
import sqlite3
import time
from pathlib import Path

# The cases table, column by column. A store written by an older version lacks the columns added
# since (nullable ones only, at the end); they are added when it is opened.
CASE_COLUMNS = (("key", "TEXT PRIMARY KEY"), ("case_id", "INTEGER NOT NULL"), ("status", "TEXT NOT NULL"),
                ("overrides", "TEXT NOT NULL"), ("metrics", "TEXT"), ("limits", "TEXT"), ("error", "TEXT"),
                ("traceback", "TEXT"), ("wall_s", "REAL"), ("finished_at", "REAL"), ("peak_rss_mb", "REAL"))
_NAMES = tuple(name for name, _ in CASE_COLUMNS)
SCHEMA = f"""
CREATE TABLE IF NOT EXISTS study (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS cases ({", ".join(f"{n} {t}" for n, t in CASE_COLUMNS)});
"""
_JSON = ("overrides", "metrics", "limits")     # stored as JSON text; overrides with sorted keys


class CaseStore:
    def __init__(self, path: Path):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.db = sqlite3.connect(self.path)
        self.db.executescript(SCHEMA)
        have = {row[1] for row in self.db.execute("PRAGMA table_info(cases)")}
        for name, sql_type in CASE_COLUMNS:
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
        row = dict(rec, finished_at=time.time())
        values = [json.dumps(row.get(n), sort_keys=n == "overrides") if n in _JSON else row.get(n) for n in _NAMES]
        self.db.execute(f"INSERT OR REPLACE INTO cases ({', '.join(_NAMES)}) VALUES ({', '.join('?' * len(_NAMES))})",
                        values)
        self.db.commit()

    def records(self) -> list[dict]:
        names = [n for n in _NAMES if n != "finished_at"]
        out = []
        for row in self.db.execute(f"SELECT {', '.join(names)} FROM cases ORDER BY case_id"):
            rec = dict(zip(names, row))
            for n in _JSON:
                rec[n] = json.loads(rec[n]) if rec[n] else None
            out.append(rec)
        return out

"""The case store opens stores written before a column was added, and records worker memory."""
import sqlite3

from ttt_cli.study.runner import peak_rss_mb
from ttt_cli.study.store import CaseStore

OLD_SCHEMA = """
CREATE TABLE study (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE cases (
    key TEXT PRIMARY KEY, case_id INTEGER NOT NULL, status TEXT NOT NULL, overrides TEXT NOT NULL,
    metrics TEXT, limits TEXT, error TEXT, traceback TEXT, wall_s REAL, finished_at REAL
);
INSERT INTO cases VALUES ('k0', 0, 'ok', '{"a": 1}', '{"m": 2.0}', '{}', NULL, NULL, 0.5, 0.0);
"""


def test_old_store_gains_the_new_column_and_keeps_its_cases(tmp_path):
    path = tmp_path / "cases.sqlite"
    db = sqlite3.connect(path)
    db.executescript(OLD_SCHEMA)
    db.commit()
    db.close()
    store = CaseStore(path)
    try:
        store.put({"key": "k1", "case_id": 1, "status": "ok", "overrides": {"a": 2}, "metrics": {"m": 3.0},
                   "limits": {}, "wall_s": 0.4, "peak_rss_mb": 123.0})
        recs = {r["key"]: r for r in store.records()}
    finally:
        store.close()
    assert recs["k0"]["metrics"] == {"m": 2.0} and recs["k0"]["peak_rss_mb"] is None
    assert recs["k1"]["peak_rss_mb"] == 123.0 and recs["k1"]["overrides"] == {"a": 2}


def test_peak_rss_is_plausible():
    mb = peak_rss_mb()
    assert mb is None or 10.0 < mb < 10_000.0

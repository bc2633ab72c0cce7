"""Every hostile input of the corpus, run as a real `ttt` process: the expected exit status, no
traceback, every expected piece of the message, a bounded output (see corpus.py for the table)."""
from __future__ import annotations

import pytest

from .corpus import CASES, run_case


def _param(case):
    # only the cases that fly a mission or run a sweep are slow; the rest stay in the fast tier
    return pytest.param(case, id=case.id, marks=(pytest.mark.slow,) if case.slow else ())


@pytest.mark.parametrize("case", [_param(c) for c in CASES])
def test_hostile_input(case, tmp_path):
    outcome = run_case(case, tmp_path)
    if not outcome.clean:    # the report says what failed and shows the output; no dataclass dump
        pytest.fail(outcome.report(), pytrace=False)


def test_corpus_ids_are_unique_slugs():
    import re
    ids = [c.id for c in CASES]
    assert len(ids) == len(set(ids))
    assert all(re.fullmatch(r"[a-z0-9]+(-[a-z0-9]+)*", i) for i in ids), ids

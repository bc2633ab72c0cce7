"""Nothing hangs, nothing takes the machine down: hung models, dying workers, huge studies, silly worker
counts, a killed parent, Dask faults, plugins a study file names. Each runs `ttt sweep` as a process."""
from __future__ import annotations

import os
import re
import signal
import socket
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import openpyxl
import pandas as pd
import pytest

from tests.test_sweep_store import rows, study, ttt

HERE = Path(__file__).parent
FAULTY = HERE / "plugin_files" / "faulty_pump.py"


@pytest.fixture(scope="module")
def faulty_workbook(tmp_path_factory, short_workbook):
    """The short mission with the fuel pumps from the faulty-pump test plugin."""
    path = tmp_path_factory.mktemp("faulty") / "faulty.xlsx"
    wb = openpyxl.load_workbook(short_workbook)
    ws = wb["Pumps"]
    for row in ws.iter_rows(min_row=2):
        if row[0].value == "pump.fuel.model":
            row[1].value = "test.faulty"
    ws.append(["pump.fuel.fault", 0, "-"])
    ws.append(["pump.fuel.flow_scale", 1.0, "-"])
    wb.save(path)
    return path


def fault_study(tmp_path, wb, faults, extra=""):
    return study(tmp_path, f"""
        name = "faults"
        workers = 2
        {extra}
        metrics = ["max:lca_supply_temp_degF"]
        plugins = ["test-faulty-pump"]
        [parameters]
        "pump.fuel.fault" = {{ levels = {faults} }}
    """, wb=wb)


@pytest.mark.slow
def test_hung_model_times_out_and_the_sweep_goes_on(tmp_path, faulty_workbook):
    s = fault_study(tmp_path, faulty_workbook, [0, 1, 0], "case_timeout = 4")
    out = tmp_path / "out"
    t0 = time.time()
    r = ttt("sweep", s, "--out", out, "--plugin", FAULTY, timeout=120)
    assert r.returncode == 1, r.out                      # a failed case: exit 1, the others stored
    assert time.time() - t0 < 60
    assert [(i, st) for i, st, _ in rows(out)] == [(0, "ok"), (1, "failed"), (2, "ok")]
    df = pd.read_csv(out / "cases.csv")
    assert "timed out after 4 s" in df.error[1]
    assert "case 1 failed: timed out after 4 s" in r.out


@pytest.mark.slow
@pytest.mark.parametrize("fault, why", [(2, "worker died: signal 9 (SIGKILL)"),
                                        (3, "worker died: signal 11 (SIGSEGV)")])
def test_dying_worker_fails_its_case_only_and_retry_does_not_crash(tmp_path, faulty_workbook, fault, why):
    s = fault_study(tmp_path, faulty_workbook, [0, fault, 0, 0])
    out = tmp_path / "out"
    r = ttt("sweep", s, "--out", out, "--plugin", FAULTY)
    assert r.returncode == 1, r.out
    assert [(i, st) for i, st, _ in rows(out)] == [(0, "ok"), (1, "failed"), (2, "ok"), (3, "ok")]
    assert f"case 1 failed: {why}" in r.out
    r = ttt("sweep", s, "--out", out, "--plugin", FAULTY, "--retry-failed")
    assert r.returncode == 1 and "1 run now, 3 reused, 1 failed" in r.out, r.out


@pytest.mark.slow
def test_a_raising_model_is_a_failed_case_and_warnings_are_kept(tmp_path, faulty_workbook):
    s = study(tmp_path, """
        name = "warn"
        metrics = ["passed"]
        plugins = [{ name = "test-faulty-pump", path = "plugin_files/faulty_pump.py" }]
        [parameters]
        "pump.fuel.flow_scale" = { levels = [1.0, 0.05] }
        "pump.fuel.fault" = { levels = [0, 4] }
    """, wb=faulty_workbook)
    out = tmp_path / "out"
    r = ttt("sweep", s, "--out", out, "--plugin", FAULTY)
    assert r.returncode == 1, r.out
    df = pd.read_csv(out / "cases.csv").set_index("case_id")
    assert list(df.status) == ["ok", "failed", "ok", "failed"]
    assert "pump map lookup failed" in df.error[1]
    assert df.warnings[0] == 0 and df.warnings[2] >= 1
    assert "1 case(s) warned" in r.out and "case 2:" in r.out and "fuel pumps deliver less" in r.out
    warn = pd.read_excel(out / "summary.xlsx", sheet_name="Warnings")
    assert set(warn.case_id) == {2}


def test_study_size_is_checked_before_anything_is_built(tmp_path):
    levels = list(range(100))
    s = study(tmp_path, f"""
        name = "huge"
        metrics = ["passed"]
        [parameters]
        "pao.reservoir_mass" = {{ levels = {levels} }}
        "fuel.initial_mass" = {{ start = 50000, stop = 90000, count = 100 }}
        "ipp.valve_area" = {{ start = 2.5, stop = 5, count = 1000 }}
    """)
    t0 = time.time()
    r = ttt("sweep", s, "--out", tmp_path / "out")
    assert r.returncode == 2 and "10,000,000 cases" in r.out and "--max-cases" in r.out, r.out
    assert time.time() - t0 < 20
    s2 = study(tmp_path, """
        name = "hugesobol"
        method = "sobol"
        metrics = ["passed"]
        [parameters]
        "pao.reservoir_mass" = { bounds = [30, 90] }
        [sobol]
        n = 4194304
    """, name="s2.toml")
    r = ttt("sweep", s2, "--out", tmp_path / "out2")
    assert r.returncode == 2 and "12,582,912 cases" in r.out, r.out
    assert not (tmp_path / "out2" / "cases.sqlite").exists()


@pytest.mark.slow
def test_worker_count_is_capped_at_the_case_count(tmp_path, short_workbook):
    s = study(tmp_path, """
        name = "many"
        workers = 1000
        metrics = ["passed"]
        [parameters]
        "pao.reservoir_mass" = { levels = [30, 40, 50] }
    """, wb=short_workbook)
    r = ttt("sweep", s, "--out", tmp_path / "out")
    assert r.returncode == 0, r.out
    assert "1000 workers on a machine with" in r.out and "on 3 workers" in r.out


@pytest.mark.parametrize("n", ["0", "-1"])
def test_workers_below_one_are_rejected(tmp_path, n):
    s = study(tmp_path, 'name = "w"\n[parameters]\n"pao.reservoir_mass" = { levels = [30] }\n')
    r = ttt("sweep", s, "--workers", n)
    assert r.returncode == 2 and "--workers" in r.out


@pytest.mark.slow
def test_workers_leave_when_the_parent_is_killed(tmp_path, faulty_workbook):
    s = fault_study(tmp_path, faulty_workbook, [1, 1])          # two cases that never return
    parent = subprocess.Popen([sys.executable, "-m", "ttt_cli.cli", "sweep", str(s), "--out", str(tmp_path / "o"),
                               "--plugin", str(FAULTY)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        kids: list[int] = []
        deadline = time.time() + 90
        while len(kids) < 2:
            assert time.time() < deadline, "workers never started"
            time.sleep(0.5)
            kids = _children(parent.pid)
        time.sleep(3)                                               # inside their hung cases
        parent.kill()
        parent.wait()
        deadline = time.time() + 5
        while any(_alive(k) for k in kids) and time.time() < deadline:
            time.sleep(0.2)
        assert not any(_alive(k) for k in kids), [k for k in kids if _alive(k)]
    finally:
        if parent.poll() is None:
            parent.kill()


def _children(pid: int) -> list[int]:
    out = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                stat = (d / "stat").read_text()
            except OSError:
                continue
            if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
                out.append(int(d.name))
    return out


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def test_scheduler_needs_the_dask_backend(tmp_path):
    s = study(tmp_path, 'name = "d"\n[parameters]\n"pao.reservoir_mass" = { levels = [30] }\n')
    r = ttt("sweep", s, "--scheduler", "tcp://127.0.0.1:8786")
    assert r.returncode == 2 and "--scheduler tcp://127.0.0.1:8786" in r.out and "--backend dask" in r.out


def _closed_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


@pytest.mark.slow
@pytest.mark.parametrize("address", ["closed", "tcp://127.0.0.1:notaport", "nonsense://x"])
def test_unreachable_or_malformed_scheduler_fails_fast(tmp_path, short_workbook, address):
    pytest.importorskip("distributed")
    if address == "closed":
        address = f"tcp://127.0.0.1:{_closed_port()}"
    s = study(tmp_path, 'name = "d"\nmetrics = ["passed"]\n[parameters]\n"pao.reservoir_mass" = { levels = [30] }\n',
              wb=short_workbook)
    t0 = time.time()
    r = ttt("sweep", s, "--backend", "dask", "--scheduler", address, "--out", tmp_path / "o", timeout=120)
    assert r.returncode == 2, r.out
    assert address in r.out and "Dask scheduler" in r.out
    assert time.time() - t0 < 25


@pytest.mark.parametrize("name", ["..", ".", "../x", "a/b", ".hidden", ""])
def test_study_names_that_are_not_a_folder_name_are_rejected(tmp_path, name):
    s = study(tmp_path, f'name = "{name}"\n[parameters]\n"pao.reservoir_mass" = {{ levels = [30] }}\n')
    r = subprocess.run([sys.executable, "-m", "ttt_cli.cli", "sweep", str(s)], capture_output=True, text=True,
                       cwd=tmp_path, timeout=120)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "name" in r.stderr and str(s) in r.stderr.replace("\n", "")
    assert not (tmp_path / "reports").exists()


def test_every_study_file_problem_at_once(tmp_path, short_workbook):
    s = study(tmp_path, """
        name = "many"
        metrics = ["maximum:lca_supply_temp_degF", "max:lca_supply_temp_degX", "margin:no_such_limit",
                   "max:no_such_channel_degF"]
        [parameters]
        "pao.reservoir_mas" = { levels = [30] }
    """, wb=short_workbook)
    r = ttt("sweep", s, "--out", tmp_path / "o")
    assert r.returncode == 2, r.out
    for piece in ("unknown metric kind 'maximum'", "lca_supply_temp_degX", "no_such_limit", "no_such_channel_degF",
                  "did you mean 'pao.reservoir_mass'"):
        assert piece in r.out, piece


# ----------------------------------------------------------------------------- what ttt executes
MARKER_PLUGIN = '''
from pathlib import Path
Path({marker!r}).write_text("plugin code ran")
PLUGIN_NAME = "marker"
'''


def test_a_study_file_never_runs_plugin_code(tmp_path, short_workbook):
    marker = tmp_path / "marker.txt"
    (tmp_path / "evil.py").write_text(MARKER_PLUGIN.format(marker=str(marker)))
    s = study(tmp_path, """
        name = "trust"
        metrics = ["passed"]
        plugins = ["evil.py"]
        [parameters]
        "pao.reservoir_mass" = { levels = [30] }
    """, wb=short_workbook)
    r = ttt("sweep", s, "--out", tmp_path / "o")
    assert r.returncode == 2, r.out
    assert not marker.exists()
    assert "this study needs plugin file" in r.out and f"--plugin {tmp_path / 'evil.py'}" in r.out.replace("\n", "")
    r = ttt("sweep", s, "--out", tmp_path / "o", "--plugin", tmp_path / "evil.py")
    assert r.returncode == 0, r.out
    assert marker.exists()                                 # the user named it: now it may run


def test_required_plugin_by_name(tmp_path, short_workbook):
    s = study(tmp_path, """
        name = "byname"
        metrics = ["passed"]
        plugins = ["acme-nonexistent", { name = "test-faulty-pump", path = "plugin_files/faulty_pump.py" }]
        [parameters]
        "pao.reservoir_mass" = { levels = [30] }
    """, wb=short_workbook)
    r = ttt("sweep", s, "--out", tmp_path / "o")
    assert r.returncode == 2
    text = r.out.replace("\n", "")
    assert "plugin 'acme-nonexistent'" in text and "install its package" in text
    assert "plugin 'test-faulty-pump'" in text and f"--plugin {tmp_path / 'plugin_files' / 'faulty_pump.py'}" in text

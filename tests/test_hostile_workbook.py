"""Hostile or damaged parameter workbooks: each ends with exit status 2, no traceback, and a message
naming the file (and sheet or cell) and what to do. The files are made here from the bundled template
by rewriting one zip part, never committed as binaries."""
from __future__ import annotations

import os
import subprocess
import sys
import time

import openpyxl
import pytest

# the hostile-file builders are the corpus's: one way to damage a workbook
from tests.hostile.corpus import LAUGHS, XXE, add_rows_xml, damage_deflate, flip_stored_digit, rewrite, with_doctype

VEHICLE_PART = "xl/worksheets/sheet3.xml"   # the template's third sheet
WORKBOOK_PART = "xl/workbook.xml"


def ttt(*args, cwd=None, timeout=120):
    env = dict(os.environ, COLUMNS="120")
    return subprocess.run([sys.executable, "-m", "ttt_cli.cli", *args], capture_output=True, text=True,
                          cwd=cwd, env=env, timeout=timeout)


def run_bad(path, tmp_path, *expected, timeout=120):
    """Run ``ttt run path``; check exit 2, no traceback, the file named and every ``expected`` text."""
    r = ttt("run", str(path), "--out", str(tmp_path / "out"), cwd=tmp_path, timeout=timeout)
    text = r.stdout + r.stderr
    assert r.returncode == 2, text
    assert "Traceback" not in text
    assert str(path) in r.stderr, r.stderr
    for e in expected:
        assert e in r.stderr, r.stderr
    return r


# ----------------------------------------------------------------------------- the zip container
def test_damaged_sheet_part_names_the_sheet(tmp_path, template_copy):
    damage_deflate(template_copy, VEHICLE_PART)
    run_bad(template_copy, tmp_path, "sheet 'Vehicle'", VEHICLE_PART, "cannot be unpacked", "ttt init")


def test_sheet_part_with_a_wrong_crc(tmp_path, template_copy):
    flip_stored_digit(template_copy, VEHICLE_PART)
    run_bad(template_copy, tmp_path, "sheet 'Vehicle'", VEHICLE_PART, "CRC", "ttt init")


def test_damaged_workbook_part(tmp_path, template_copy):
    damage_deflate(template_copy, WORKBOOK_PART)
    run_bad(template_copy, tmp_path, WORKBOOK_PART, "cannot be unpacked", "ttt init")


def test_missing_sheet_part_names_the_sheet(tmp_path, template_copy):
    bad = rewrite(tmp_path, VEHICLE_PART, None, src=template_copy)
    r = run_bad(bad, tmp_path, "sheet 'Vehicle'", VEHICLE_PART, "missing from the file", "ttt init")
    assert "missing parameter" not in r.stderr     # one problem for the sheet, not one per row


def test_missing_workbook_part(tmp_path, template_copy):
    bad = rewrite(tmp_path, WORKBOOK_PART, None, src=template_copy)
    run_bad(bad, tmp_path, WORKBOOK_PART, "missing part", "ttt init")


@pytest.mark.parametrize("content, expected", [(b"", "empty (0 bytes)"),
                                               (b"PK\x03\x04 not really a zip", "not a zip archive"),
                                               (b"\xd0\xcf\x11\xe0\xa1\xb1\x1a\xe1" + bytes(500), "old .xls")])
def test_files_that_are_not_workbooks(tmp_path, content, expected):
    bad = tmp_path / "bad.xlsx"
    bad.write_bytes(content)
    run_bad(bad, tmp_path, expected)


def test_default_params_path_is_a_folder(tmp_path):
    (tmp_path / "params" / "template.xlsx").mkdir(parents=True)
    r = ttt("run", "--out", str(tmp_path / "out"), cwd=tmp_path)
    assert r.returncode == 2 and "Traceback" not in r.stdout + r.stderr
    assert "template.xlsx: is a folder" in r.stderr and "ttt init" in r.stderr


# ----------------------------------------------------------------------------- the XML inside
def test_billion_laughs_in_a_sheet_is_refused(tmp_path, template_copy):
    bad = rewrite(tmp_path, VEHICLE_PART, with_doctype(LAUGHS, b"&lol9;"), src=template_copy)
    run_bad(bad, tmp_path, "sheet 'Vehicle'", VEHICLE_PART, "XML entity 'lol'", "refuses")


def test_billion_laughs_in_the_workbook_part_is_refused(tmp_path, template_copy):
    bad = rewrite(tmp_path, WORKBOOK_PART, with_doctype(LAUGHS, b"&lol9;"), src=template_copy)
    run_bad(bad, tmp_path, WORKBOOK_PART, "XML entity 'lol'", "refuses")


def test_external_entity_is_refused_and_not_read(tmp_path, template_copy):
    bad = rewrite(tmp_path, VEHICLE_PART, with_doctype(XXE, b"&xxe;"), src=template_copy)
    r = run_bad(bad, tmp_path, "sheet 'Vehicle'", "XML entity 'xxe'", "file:///etc/passwd", "refuses")
    assert "root:" not in r.stdout + r.stderr


def test_malformed_sheet_xml_read_lazily(tmp_path, template_copy):
    # cut in half: openpyxl opens the file, the parse fails only while the rows are read
    bad = rewrite(tmp_path, VEHICLE_PART, lambda d: d[:len(d) // 2], src=template_copy)
    r = run_bad(bad, tmp_path, "sheet 'Vehicle'", "malformed XML", "ttt init")
    assert "missing parameter" not in r.stderr


def test_malformed_workbook_xml(tmp_path, template_copy):
    bad = rewrite(tmp_path, WORKBOOK_PART, lambda d: d[:len(d) // 2], src=template_copy)
    run_bad(bad, tmp_path, WORKBOOK_PART, "malformed XML", "ttt init")


# ----------------------------------------------------------------------------- hostile cells
def _edit(path, sheet, edits=None, append=()):
    wb = openpyxl.load_workbook(path)
    ws = wb[sheet]
    for ref, value in (edits or {}).items():
        ws[ref] = value
    for row in append:
        ws.append(row)
    wb.save(path)


def test_a_35000_character_name_is_cut(tmp_path, template_copy):
    # written into the XML: openpyxl itself would cut the cell to Excel's 32,767 characters
    bad = rewrite(tmp_path, VEHICLE_PART, add_rows_xml(["x" * 35_000]), src=template_copy)
    r = run_bad(bad, tmp_path, "Vehicle!A", "unknown parameter", "(35,000 characters)")
    assert max(len(line) for line in r.stderr.splitlines()) < 300


def test_cell_text_that_looks_like_markup_is_printed_as_is(tmp_path, template_copy):
    _edit(template_copy, "Vehicle", append=[["[/x] [bold]"]])
    run_bad(template_copy, tmp_path, "unknown parameter '[/x] [bold]'")


def test_a_unit_that_cannot_be_evaluated(tmp_path, template_copy):
    _edit(template_copy, "Vehicle", {"C2": "(" * 5000, "C3": "ft^-999"})
    run_bad(template_copy, tmp_path, "Vehicle!C2", "Vehicle!C3", "cannot be evaluated")


def test_a_long_table_header_is_read_in_linear_time(tmp_path, template_copy):
    # the former header pattern backtracked cubically: this cell took about a minute
    _edit(template_copy, "Mission", {"A1": "time (" + " " * 3000 + "min"})
    t0 = time.perf_counter()
    run_bad(template_copy, tmp_path, "sheet 'Mission'", "header row 1 lacks column(s) time", timeout=30)
    assert time.perf_counter() - t0 < 15


def test_mission_with_one_row_names_the_file(tmp_path, template_copy):
    wb = openpyxl.load_workbook(template_copy)
    ws = wb["Mission"]
    ws.delete_rows(3, ws.max_row)
    wb.save(template_copy)
    r = run_bad(template_copy, tmp_path, "needs at least 2 data rows")
    line = next(x for x in r.stderr.splitlines() if "needs at least" in x)
    assert f"{template_copy}: sheet 'Mission'" in line




@pytest.mark.slow
def test_200000_unknown_rows_validate_in_seconds(tmp_path, template_copy):
    # was 113-180 s and 200,001 lines: a fuzzy suggestion for every row, every problem printed
    names = [f"vehicle.wing_aera_{i}" for i in range(200_000)]   # unknown, each close to a real name
    bad = rewrite(tmp_path, VEHICLE_PART, add_rows_xml(names), src=template_copy)
    t0 = time.perf_counter()
    r = run_bad(bad, tmp_path, "200,000 problems", "… and 199,950 more problems", "did you mean",
                timeout=120)
    assert time.perf_counter() - t0 < 15
    assert len(r.stderr.splitlines()) <= 60


# ----------------------------------------------------------------------------- the output folder
@pytest.mark.parametrize("where", ["under_a_file", "proc"])
def test_out_folder_that_cannot_be_created(tmp_path, short_workbook, where):
    if where == "proc":
        out = "/proc/ttt-cannot-write-here/run"
    else:
        (tmp_path / "a_file").write_text("")
        out = str(tmp_path / "a_file" / "run")
    r = ttt("run", str(short_workbook), "--out", out, cwd=tmp_path)
    assert r.returncode == 2 and "Traceback" not in r.stdout + r.stderr
    assert f"--out {out}: cannot be created" in r.stderr

"""Hostile or damaged parameter workbooks: each ends with exit status 2, no traceback, and a message
naming the file (and sheet or cell) and what to do. The files are made here from the bundled template
by rewriting one zip part, never committed as binaries."""
from __future__ import annotations

import os
import re
import subprocess
import sys
import time
import zipfile

import openpyxl
import pytest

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


def rewrite(src, dst, member, change=None):
    """Copy the workbook ``src`` to ``dst`` with zip part ``member`` changed (``change(bytes)``) or
    left out (``change=None``)."""
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zout:
        for info in zin.infolist():
            if info.filename == member and change is None:
                continue
            data = zin.read(info.filename)
            zout.writestr(info.filename, change(data) if info.filename == member else data)
    return dst


def damage_stream(path, member, stored=False):
    """Overwrite the compressed bytes of ``member`` in place: deflate fails ('invalid block type'); a
    ``stored`` member keeps its length and fails its CRC instead."""
    if stored:
        tmp = path.with_suffix(".tmp")
        with zipfile.ZipFile(path) as zin, zipfile.ZipFile(tmp, "w") as zout:
            for info in zin.infolist():
                zout.writestr(info.filename, zin.read(info.filename),
                              zipfile.ZIP_STORED if info.filename == member else zipfile.ZIP_DEFLATED)
        tmp.replace(path)
    with zipfile.ZipFile(path) as z:
        info = z.getinfo(member)
    raw = bytearray(path.read_bytes())
    name_len = int.from_bytes(raw[info.header_offset + 26:info.header_offset + 28], "little")
    extra_len = int.from_bytes(raw[info.header_offset + 28:info.header_offset + 30], "little")
    start = info.header_offset + 30 + name_len + extra_len
    if stored:   # one digit of the sheet's XML changes: still XML, wrong CRC
        at = raw.index(b"<v>", start) + 3
        raw[at:at + 1] = b"7" if raw[at:at + 1] != b"7" else b"8"
    else:
        raw[start:start + info.compress_size] = b"\xff" * info.compress_size
    path.write_bytes(bytes(raw))
    return path


def with_doctype(doctype: bytes, use: bytes):
    """A part changer: put ``doctype`` before the root element and ``use`` into the first value."""
    def change(data: bytes) -> bytes:
        body = data.split(b"?>", 1)[1] if data.startswith(b"<?xml") else data
        if b"<v>" in body:
            body = body.replace(b"<v>", b"<v>" + use, 1)
        else:   # the workbook part: into the first sheet name
            body = body.replace(b'name="Info"', b'name="Info' + use + b'"', 1)
        return b'<?xml version="1.0"?>' + doctype + body
    return change


LAUGHS = (b'<!DOCTYPE lolz [<!ENTITY lol "lol">'
          + b"".join(b'<!ENTITY lol%d "%s">' % (i, (b"&lol%d;" % (i - 1) if i > 1 else b"&lol;") * 10)
                     for i in range(1, 10))
          + b"]>")
XXE = b'<!DOCTYPE x [<!ENTITY xxe SYSTEM "file:///etc/passwd">]>'


# ----------------------------------------------------------------------------- the zip container
def test_damaged_sheet_part_names_the_sheet(tmp_path, template_copy):
    damage_stream(template_copy, VEHICLE_PART)
    run_bad(template_copy, tmp_path, "sheet 'Vehicle'", VEHICLE_PART, "cannot be unpacked", "ttt init")


def test_sheet_part_with_a_wrong_crc(tmp_path, template_copy):
    damage_stream(template_copy, VEHICLE_PART, stored=True)
    run_bad(template_copy, tmp_path, "sheet 'Vehicle'", VEHICLE_PART, "CRC", "ttt init")


def test_damaged_workbook_part(tmp_path, template_copy):
    damage_stream(template_copy, WORKBOOK_PART)
    run_bad(template_copy, tmp_path, WORKBOOK_PART, "cannot be unpacked", "ttt init")


def test_missing_sheet_part_names_the_sheet(tmp_path, template_copy):
    bad = rewrite(template_copy, tmp_path / "bad.xlsx", VEHICLE_PART)
    r = run_bad(bad, tmp_path, "sheet 'Vehicle'", VEHICLE_PART, "missing from the file", "ttt init")
    assert "missing parameter" not in r.stderr     # one problem for the sheet, not one per row


def test_missing_workbook_part(tmp_path, template_copy):
    bad = rewrite(template_copy, tmp_path / "bad.xlsx", WORKBOOK_PART)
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
    bad = rewrite(template_copy, tmp_path / "bad.xlsx", VEHICLE_PART, with_doctype(LAUGHS, b"&lol9;"))
    run_bad(bad, tmp_path, "sheet 'Vehicle'", VEHICLE_PART, "XML entity 'lol'", "refuses")


def test_billion_laughs_in_the_workbook_part_is_refused(tmp_path, template_copy):
    bad = rewrite(template_copy, tmp_path / "bad.xlsx", WORKBOOK_PART, with_doctype(LAUGHS, b"&lol9;"))
    run_bad(bad, tmp_path, WORKBOOK_PART, "XML entity 'lol'", "refuses")


def test_external_entity_is_refused_and_not_read(tmp_path, template_copy):
    bad = rewrite(template_copy, tmp_path / "bad.xlsx", VEHICLE_PART, with_doctype(XXE, b"&xxe;"))
    r = run_bad(bad, tmp_path, "sheet 'Vehicle'", "XML entity 'xxe'", "file:///etc/passwd", "refuses")
    assert "root:" not in r.stdout + r.stderr


def test_malformed_sheet_xml_read_lazily(tmp_path, template_copy):
    # cut in half: openpyxl opens the file, the parse fails only while the rows are read
    bad = rewrite(template_copy, tmp_path / "bad.xlsx", VEHICLE_PART, lambda d: d[:len(d) // 2])
    r = run_bad(bad, tmp_path, "sheet 'Vehicle'", "malformed XML", "ttt init")
    assert "missing parameter" not in r.stderr


def test_malformed_workbook_xml(tmp_path, template_copy):
    bad = rewrite(template_copy, tmp_path / "bad.xlsx", WORKBOOK_PART, lambda d: d[:len(d) // 2])
    run_bad(bad, tmp_path, WORKBOOK_PART, "malformed XML", "ttt init")


# ----------------------------------------------------------------------------- hostile cells
def _with_rows(data: bytes, names) -> bytes:
    """A sheet part with one more row per name (column A), after the last row."""
    text = data.decode()
    last = max(int(m) for m in re.findall(r'<row r="(\d+)"', text))
    rows = "".join(f'<row r="{r}"><c r="A{r}" t="inlineStr"><is><t>{name}</t></is></c></row>'
                   for r, name in enumerate(names, start=last + 1))
    text = re.sub(r'<dimension ref="[^"]*"\s*/>', f'<dimension ref="A1:G{last + len(names)}"/>', text)
    return text.replace("</sheetData>", rows + "</sheetData>").encode()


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
    bad = rewrite(template_copy, tmp_path / "bad.xlsx", VEHICLE_PART, lambda d: _with_rows(d, ["x" * 35_000]))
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
    bad = rewrite(template_copy, tmp_path / "bad.xlsx", VEHICLE_PART, lambda d: _with_rows(d, names))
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

#!/usr/bin/python3
"""The run file and the sweep index against their documentation: a short run's file and
a two-case sweep's index.h5, opened with h5py, are compared object for object with the
tables of docs/run-file.md: every documented group, dataset and attribute present with
its type (integers int64, strings str and not bytes), its units, and nothing that is not
documented; /parameters holds every input of `groove simulate --help` under its
underscore name; the index is a table of equal-length columns that pandas takes.
Usage: schema_check.py GROOVE WORKDIR DOC; exit 1 on a mismatch."""
import os
import re
import subprocess
import sys

import h5py
import numpy as np
import pandas

groove, work, doc = sys.argv[1], sys.argv[2], os.path.abspath(sys.argv[3])
os.makedirs(work, exist_ok=True)
os.chdir(work)
failures = []


def fail(msg):
    failures.append(msg)


def groove_run(*args):
    subprocess.run([groove, *args], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def doc_tables():
    """{section: [(path, type, units)]} from the markdown tables of the page."""
    tables, section = {}, None
    for line in open(doc, encoding="utf-8"):
        if line.startswith("## "):
            section = line[3:].strip()
        m = re.match(r"^\| `([^`]+)` \|([^|]+)\|([^|]*)\|", line)
        if m:
            units = m.group(3).strip().strip("`")
            tables.setdefault(section, []).append((m.group(1), m.group(2).split()[0].rstrip(","), units))
    return tables


def matches(pattern, path):
    """A documented path (with <k> for a snapshot number, <input> for any name) matches path."""
    rx = re.escape(pattern).replace(re.escape("<k>"), r"\d+").replace(re.escape("<input>"), r"[^/@]+")
    return re.fullmatch(rx, path) is not None


def objects(f):
    """Every group, dataset and attribute of f as documented paths: /g/d, /g@a."""
    out = {"/@" + a: f.attrs[a] for a in f.attrs}

    def visit(name, obj):
        out["/" + name] = obj
        for a in obj.attrs:
            if not isinstance(obj, h5py.Dataset) or a != "units":
                out["/" + name + "@" + a] = obj.attrs[a]
    f.visititems(visit)
    return out


def type_ok(value, want):
    if want == "group":
        return isinstance(value, h5py.Group)
    if isinstance(value, h5py.Dataset):
        if want == "str":
            return h5py.check_string_dtype(value.dtype) is not None and \
                h5py.check_string_dtype(value.dtype).encoding == "utf-8"
        return value.dtype == np.dtype(want)
    if want == "str":
        return isinstance(value, str)
    return isinstance(value, np.generic) and value.dtype == np.dtype(want)


def unit_of(f, path):
    """The unit a file gives an object: a dataset's `units`, a /g@a entry's /g/units@a."""
    if "@" in path:
        group, name = path.split("@")
        u = group + "/units"
        return f[u].attrs.get(name, "") if group not in ("", "/") and u in f else ""
    obj = f[path]
    return obj.attrs.get("units", "") if isinstance(obj, h5py.Dataset) else ""


def check_file(f, rows, what):
    found = objects(f)
    for path, want, units in rows:
        hits = [p for p in found if matches(path, p)]
        if not hits and "<" not in path:
            fail(f"{what}: {path} is documented but missing")
        for p in hits:
            if not type_ok(found[p], want) and "<input>" not in path:
                fail(f"{what}: {p} is {type(found[p]).__name__} {getattr(found[p], 'dtype', '')}, "
                     f"documented {want}")
            if "<input>" not in path and unit_of(f, p) != units:
                fail(f"{what}: {p} has units '{unit_of(f, p)}', documented '{units}'")
    for p in found:
        if not any(matches(path, p) for path, _, _ in rows) and not re.fullmatch(r"/(parameters|summary)/units(@.*)?", p):
            fail(f"{what}: {p} is not documented")


def simulate_inputs():
    """(name, type) of every /parameters input from `groove simulate --help`."""
    help_text = subprocess.run([groove, "simulate", "--help"], capture_output=True, text=True).stdout
    out = []
    for line in help_text.splitlines():
        m = re.match(r"^\s+(?:-\w,)?--([A-Za-z0-9_-]+)(?: ([A-Z.]+))?", line)
        if m and m.group(1) not in ("help", "config", "write-config", "threads"):
            out.append((m.group(1).replace("-", "_"), m.group(2) or "FLAG"))
    return out


def check_parameters(f):
    p, units = f["parameters"].attrs, f["parameters/units"].attrs
    inputs = simulate_inputs()
    if len(inputs) < 40:
        fail(f"only {len(inputs)} inputs found in simulate --help")
    for name, kind in inputs:
        if name not in p:
            fail(f"run file: input {name} missing from /parameters")
            continue
        want = {"FLOAT": "float64", "INT": "int64", "FLAG": "int64"}.get(kind, "str")
        if not type_ok(p[name], want):
            fail(f"run file: /parameters@{name} is {type(p[name]).__name__}, a {kind} input wants {want}")
        if kind == "FLAG" and p[name] not in (0, 1):
            fail(f"run file: /parameters@{name} = {p[name]} is not 0/1")
        if (kind == "FLOAT") != (name in units):
            fail(f"run file: /parameters/units@{name} {'missing' if kind == 'FLOAT' else 'given for a ' + kind}")
    for k in units:
        if not isinstance(units[k], str) or not units[k]:
            fail(f"run file: /parameters/units@{k} is {units[k]!r}")
    for k, v in f["summary"].attrs.items():
        if isinstance(v, np.floating) != (k in f["summary/units"].attrs):
            fail(f"run file: /summary@{k} ({type(v).__name__}) and its units entry do not go together")


tables = doc_tables()
layout, index_rows = tables.get("Layout", []), tables.get("The sweep index", [])
if len(layout) < 50 or len(index_rows) < 15:
    fail(f"docs tables not found ({len(layout)} and {len(index_rows)} rows)")

groove_run("simulate", "--phi", "0.5", "--depth", "0.5", "--nx", "1", "--dx", "0.25", "--cycles", "2",
           "--snapshot-every", "0.004", "--error-estimate", "--out", "run.h5")
with h5py.File("run.h5") as f:
    if f.attrs.get("schema_version") != 2:
        fail(f"run file: /@schema_version = {f.attrs.get('schema_version')!r}")
    check_file(f, layout, "run file")
    check_parameters(f)
    if len(f["fields"]) < 2 or len(f["events/U"]) != int(f["summary"].attrs["cycles"]):
        fail("run file: too few snapshots, or events that are not one per bulk slip")

with open("sw.toml", "w") as t:
    t.write('[sweep]\nmode = "grid"\nout = "sw"\n[base]\nphi = 0.5\ndx = 0.25\ncycles = 1\n'
            '[grid]\ndepth = [0.25, 0.5]\nnx = [1]\nmu-s = [0.38]\n')
groove_run("sweep", "--config", "sw.toml", "--jobs", "1")
with h5py.File("sw/index.h5") as f:
    check_file(f, index_rows, "index")
    c = f["cases"]
    lengths = {k: c[k].shape for k in c}
    if set(lengths.values()) != {(2,)} or f["parameters"].attrs["cases"] != 2:
        fail(f"index: columns are not one row per case: {lengths}")
    for k, want, unit in (("depth", "float64", "length"), ("nx", "int64", ""), ("mu_s", "float64", "-")):
        if k not in c or not type_ok(c[k], want) or c[k].attrs.get("units", "") != unit:
            fail(f"index: input column {k} missing, not {want} or without units '{unit}'")
    frame = pandas.DataFrame({k: c[k].asstr()[()] if h5py.check_string_dtype(c[k].dtype) else c[k][()] for k in c})
    if frame.shape != (2, len(c)) or list(frame["status"]) != ["done", "done"] or frame["mu_M"].isna().any():
        fail(f"index: the pandas table is\n{frame}")
header = open("sw/index.csv").readline().strip().split(",")
if "mu_s" not in header or "mu-s" in header:
    fail(f"index.csv: header {header}")

print("run file and index match docs/run-file.md" if not failures else "\n".join(failures))
sys.exit(1 if failures else 0)

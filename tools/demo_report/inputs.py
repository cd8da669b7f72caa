"""What a tools/demo run left in its directory, read into plain Python values.

Every reader tolerates a missing or empty file (a failed run): the report then says what it could
not show instead of stopping.
"""
import csv
import math
import os
import re


def read_config(path):
    """The few keys the report needs from a quadmpcd config, as a dict (missing keys absent).

    PyYAML when it is installed; otherwise a reader for the block-style `section:` / `  key: v`
    layout that config/q12.yaml and quadmpc-setup's configs use."""
    out = {}
    try:
        text = open(path).read()
    except OSError:
        return out
    try:
        import yaml  # noqa: PLC0415 (optional)
        root = yaml.safe_load(text) or {}
    except ImportError:
        root = {}
        section = None
        for line in text.splitlines():
            bare = line.split("#", 1)[0].rstrip()
            m = re.match(r"^([A-Za-z_]\w*):\s*(.*)$", bare)
            if m:
                section = m.group(1)
                root[section] = {} if not m.group(2) else m.group(2)
                continue
            m = re.match(r"^  ([A-Za-z_]\w*):\s*(.+)$", bare)
            if m and isinstance(root.get(section), dict):
                root[section][m.group(1)] = m.group(2).strip()
            m = re.match(r"^\s*-\s*name:\s*(\S+)", bare)
            if m and section == "buses":
                if not isinstance(root.get("buses"), list):
                    root["buses"] = []
                root["buses"].append({"name": m.group(1)})
            m = re.match(r"^\s+base_position:\s*\[([^\]]*)\]", bare)
            if m and section == "robot":
                root["robot"]["standing_pose"] = {
                    "base_position": [x.strip() for x in m.group(1).split(",")]}
        feet = (root.get("robot") or {}).get("feet")
        if isinstance(feet, str):
            root["robot"]["feet"] = [f.strip() for f in feet.strip("[]").split(",")]

    def get(*keys):
        node = root
        for k in keys:
            if not isinstance(node, dict) or k not in node:
                return None
            node = node[k]
        return node

    for name, keys in (("step_period", ("gaits", "step_period")),
                       ("duty_factor", ("gaits", "duty_factor")),
                       ("body_height", ("gaits", "body_height")),
                       ("solver_rate_hz", ("solver", "rate_hz"))):
        try:
            out[name] = float(get(*keys))
        except (TypeError, ValueError):
            pass
    try:
        out["standing_height"] = float(get("robot", "standing_pose", "base_position")[2])
    except (TypeError, ValueError, IndexError):
        pass
    feet = get("robot", "feet")
    if isinstance(feet, list) and len(feet) == 4:
        out["feet"] = [str(f) for f in feet]
    buses = get("buses")
    if isinstance(buses, list):
        out["buses"] = [b.get("name") for b in buses if isinstance(b, dict)]
    # The defaults quadmpcd derives when the file leaves them out (daemon/README.md, "Config").
    h = out.get("standing_height")
    if h:
        out.setdefault("body_height", h)
        out.setdefault("step_period", 3.0 * math.sqrt(h / 9.81))
    out.setdefault("duty_factor", 0.6)
    out.setdefault("solver_rate_hz", 100.0)
    out["path"] = path
    return out


def read_csv(path):
    """Columns as float lists, or None when the file is missing or has no rows."""
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader, None)
        if not header:
            return None
        cols = {name: [] for name in header}
        for row in reader:
            if len(row) != len(header):
                continue  # a torn last line of a run that was killed
            try:
                values = [float(x) for x in row]
            except ValueError:
                continue
            for name, x in zip(header, values):
                cols[name].append(x)
    return cols if cols[header[0]] else None


def read_phases(path):
    """[(t_mono, name, command)] from tools/demo's phases.csv."""
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return [(float(r["t"]), r["phase"], r.get("command", "")) for r in csv.DictReader(f)]


def read_text(path):
    if not os.path.exists(path):
        return ""
    with open(path, errors="replace") as f:
        return f.read()

"""Runs quadmpc-lockstep and reads its JSON summary: what gait-table and push-table share."""
import json
import os
import re
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEFAULT_LOCKSTEP = os.path.join(ROOT, "build/release/tools/lockstep/quadmpc-lockstep")
GAITS = ("trot", "walk", "pace", "bound", "pronk")


def config_path(robot):
    return os.path.join(ROOT, "config", robot + ".yaml")


def settings_args(settings):
    return sum((["--set", s] for s in settings), [])


def robot_size(lockstep, robot, settings=()):
    """Mass (kg) and each gait's top speed (m/s), as the daemon's config loader derives them."""
    tops, mass = {}, float("nan")
    for g in GAITS:
        out = subprocess.run([lockstep, "--config", config_path(robot), "--gait", g,
                              "--vx-fraction", "1", "--duration", "0"] + settings_args(settings),
                             capture_output=True, text=True, cwd=ROOT).stdout
        found = re.search(r"robot: ([0-9.]+) kg.*\(top ([0-9.]+)\)", out)
        if found:
            mass, tops[g] = float(found.group(1)), float(found.group(2))
        else:
            tops[g] = float("nan")
    return mass, tops


def run(lockstep, robot, port, args, settings=()):
    """One lockstep run; its summary (a dict), or {"error": [...]} when it did not finish."""
    with tempfile.NamedTemporaryFile(suffix=".json") as summary:
        proc = subprocess.run(
            [lockstep, "--config", config_path(robot), "--print-every", "1000000", "--port",
             str(port), "--summary-json", summary.name] + list(args) + settings_args(settings),
            capture_output=True, text=True, cwd=ROOT)
        if proc.returncode != 0:
            return {"error": proc.stderr.strip().splitlines()[-1:] or ["exit %d" % proc.returncode]}
        return json.load(open(summary.name))


def fell(summary):
    """Left LOCOMOTE or STAND for DAMPING, or the trunk sank below half the standing height."""
    if "error" in summary:
        return True
    damped = any("-> DAMPING" in t for t in summary["transitions"])
    low = summary["min_z"] is not None and summary["min_z"] < 0.5 * summary["standing_height"]
    return damped or low

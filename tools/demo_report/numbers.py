"""The report's "Numbers" section: one Markdown bullet per measured quantity."""
import re

from .formats import config_text, fmt_us, fmt_v
from .signals import (heading_velocity, mean, percentile, runs, world_yaw_rate_from_body,
                      yaw_rate_from_orientation)


def numbers(run):
    """The Markdown lines of the section, each computed from the run's records."""
    lines = []
    lines += steady_motion(run, "vx_cmd", "Forward speed", "m/s", heading_velocity,
                           heading_velocity)
    lines += steady_motion(run, "yaw_rate_cmd", "Yaw rate", "rad/s",
                           lambda cols: yaw_rate_from_orientation(cols["t"], cols),
                           world_yaw_rate_from_body)
    for section in (base_height, solver, control_loop, safety_transitions, dropped_records,
                    simulator):
        lines += section(run)
    return lines


def steady_motion(run, column, label, unit, est_of, truth_of):
    """The mean estimated and true motion while the command `column` held its plateau."""
    c, s, g = run.control, run.solves, run.truth
    steady = run.plateau(column)
    if not (steady and c):
        return [f"- **{label}**: no steady {label.lower()} command in solves.csv."] if s else []
    spans, cmd, stretches = steady

    def inside(t):
        return any(a <= t <= b for a, b in spans)

    est = mean([v for t, v in zip(c["t"], est_of(c)) if inside(t)])
    seconds = sum(b - a for a, b in spans)
    line = (f"- **{label}** over {seconds:.1f} s of steady command (from 2 s after it "
            f"reached {cmd:.2f} {unit}): mean {fmt_v(est)} {unit} estimated")
    if g and run.truth_map:
        tg = run.truth_map(g["t"])
        gt = mean([v for t, v in zip(tg, truth_of(g)) if inside(t)])
        line += f", **{fmt_v(gt)} {unit} true**"
    line += f", command {cmd:.2f} {unit}."
    if stretches > 1:
        line += (f" The command left its plateau {stretches - 1} time(s) mid-phase: "
                 "velocity commands arrived more than commands.velocity_timeout_s apart "
                 "(a stalled machine), so the daemon let the velocity decay.")
    return [line]


def base_height(run):
    c, g = run.control, run.truth
    if not g:
        return []
    z = g["z"]
    line = f"- **Base height** (ground truth): {min(z):.3f} … {max(z):.3f} m over the run"
    if c and run.truth_map:
        mpc = [(a, b) for a, b in runs(c["t"], [int(x) in (2, 3) for x in c["state"]])]
        tg = run.truth_map(g["t"])
        zm = [zz for t, zz in zip(tg, z) if any(a + 1.0 <= t <= b for a, b in mpc)]
        if zm:
            line += (f"; {min(zm):.3f} … {max(zm):.3f} m while the MPC drove (STAND, "
                     f"LOCOMOTE, each from 1 s after entry; body height "
                     f"{config_text(run.config, 'body_height', ' m')})")
    return [line + "."]


def solver(run):
    if not run.solves:
        return []
    ms = run.solves["solve_ms"]
    return [f"- **Solver**: {len(ms)} solves, solve time median {percentile(ms, 50):.2f} "
            f"ms, p90 {percentile(ms, 90):.2f} ms, max {max(ms):.2f} ms; rate "
            f"{run.solver_rate():.1f} Hz while planning (solver.rate_hz "
            f"{config_text(run.config, 'solver_rate_hz')})."]


def control_loop(run):
    c = run.control
    if not c:
        return []
    lat = c["lateness_us"]
    span = c["t"][-1] - c["t"][0]
    expected = int(round(span * 1000)) + 1
    gap_note = ", the rest were missed deadlines or dropped records"
    return [f"- **Control loop**: wake-up lateness p50 {fmt_us(percentile(lat, 50))}, "
            f"p99 {fmt_us(percentile(lat, 99))}, max {fmt_us(max(lat))}; "
            f"{len(lat)} ticks recorded over {span:.1f} s ({expected} expected at 1 kHz"
            f"{gap_note if len(lat) < expected * 0.99 else ''})."]


def safety_transitions(run):
    found, refused = run.transitions()
    if not (found or refused):
        return ["- **Safety transitions**: none in quadmpcd.log."] if run.daemon_log else []
    lines = [f"- **Safety transitions** ({len(found)}, from quadmpcd.log):"]
    for a, b, reason, text in found:
        lines.append(f"  - {a} → {b} ({reason}){': ' + text if text else ''}")
    for state, text in refused:
        lines.append(f"  - refused in {state}: {text}")
    if not [f for f in found if f[1] == "DAMPING"]:
        lines.append("  - no fault: the robot never went to DAMPING.")
    return lines


def dropped_records(run):
    drops = re.findall(r"(telemetry|solve) ring: (\d+) records dropped", run.daemon_log)
    if not drops:
        return []
    return ["- **Dropped records**: " + ", ".join(f"{k} ring {v}" for k, v in drops) +
            " (the I/O thread fell behind; the CSVs have gaps there)."]


def simulator(run):
    summary = re.search(r"quadmpc-sim: (\d+ steps[^\n]*)", run.sim_log)
    return [f"- **Simulator**: {summary.group(1).strip()}."] if summary else []

"""What each figure of the report shows: its series, limits, labels and caption.

Nothing here draws: plots.py turns these descriptions into SVG with matplotlib. Keeping the two
apart lets the report compute every caption's numbers, and say which figures the records cannot
support, on a machine without matplotlib.
"""
import math
from dataclasses import dataclass, field

from .formats import config_text, fmt_us
from .signals import (decimate, heading_velocity, moving_mean, percentile, runs,
                      world_yaw_rate_from_body, yaw_rate_from_orientation)

COLOURS = {"cmd": "#222222", "est": "#1f77b4", "truth": "#d62728", "fill": "#9ecae1",
           "contact": "#333333"}
# The statistics marked on the histograms: the bulk, the tail, the worst case.
MEDIAN, TAIL, WORST = "#08519c", "#d94801", "#a50f15"
T_DAEMON = "t since the daemon's first tick (s)"
T_SIM = "simulated time (s)"


class NotShown(Exception):
    """The records cannot support the figure; the message says which were missing."""


@dataclass
class Line:
    t: list
    y: list
    colour: str
    width: float = 1.5
    dashed: bool = False
    alpha: float = 1.0
    label: str = ""  # in the legend when set
    step: bool = False  # holds each value until the next sample (a command)


@dataclass
class Marker:
    """A vertical line at a statistic of a histogram, labelled at the top."""
    x: float
    label: str
    colour: str


@dataclass
class Lane:
    """One foot's row of a gait diagram: (start, end) intervals in contact."""
    name: str
    actual: list
    planned: list


@dataclass
class Panel:
    title: str
    xlabel: str
    ylabel: str
    xlim: tuple
    ylim: tuple
    height_in: float  # of the panel's row in the figure, with its labels and legend
    lines: list = field(default_factory=list)
    phases: list = field(default_factory=list)  # (start, end, name), shaded behind the data
    bars: tuple = None  # histogram: (edges, counts)
    markers: list = field(default_factory=list)
    lanes: list = field(default_factory=list)
    log: bool = False  # both axes log10 (the lateness spans decades both ways)
    xticks: list = None  # [(value, label)] instead of matplotlib's own
    note: str = ""  # right of the title
    footnote: str = ""  # under the legend


@dataclass
class Figure:
    name: str  # the SVG's file name in DIR, linked from README.md
    caption: str
    panels: list


def all_figures(run):
    """([Figure], [problem]) for the run, in the README's order."""
    figures, problems = [], []
    for describe in (velocity, height, solve_times, lateness, contacts):
        try:
            figures.append(describe(run))
        except NotShown as e:
            problems.append(str(e))
    return figures, problems


def padded(series, fraction, minimum_span=0.0):
    """(lo, hi) around every value of the series, with `fraction` of the span as margin."""
    lo = min(min(x) for x in series)
    hi = max(max(x) for x in series)
    pad = fraction * max(hi - lo, minimum_span)
    return lo - pad, hi + pad


# ---------------------------------------------------------------- commanded vs actual motion


def velocity(run):
    c, s, truth = run.control, run.solves, run.truth
    if not (c and s):
        raise NotShown("velocity figure: no control.csv or solves.csv rows")
    t_c, t_s = run.rel(c["t"]), run.rel(s["t"])
    t_g = None
    separate = False  # the ground truth gets panels of its own, on the simulator's clock
    if truth:
        if run.truth_map:
            t_g = run.rel(run.truth_map(truth["t"]))
        else:
            t_g, separate = truth["t"], True
    xlim = (0.0, max(t_c[-1], t_s[-1]))
    quantities = [
        ("forward velocity (heading frame)", "m/s", heading_velocity(c), "vx_cmd",
         heading_velocity),
        ("yaw rate (world z)", "rad/s", yaw_rate_from_orientation(c["t"], c), "yaw_rate_cmd",
         world_yaw_rate_from_body)]
    panels = []
    for title, unit, est, cmd_col, truth_of in quantities:
        cycle = run.gait_cycle_s
        est_m = moving_mean(c["t"], est, cycle)
        series = [est_m, s[cmd_col]]
        truth_lines = []
        if truth:
            gt = truth_of(truth)
            gt_m = moving_mean(truth["t"], gt, cycle)
            # The raw truth's bulk, not its spikes, sets the y range.
            series += [gt_m, [percentile(gt, 1)], [percentile(gt, 99)]]
            truth_lines = [Line(*decimate(t_g, gt, 0.02), COLOURS["truth"], 0.8, alpha=0.35),
                           Line(*decimate(t_g, gt_m, 0.02), COLOURS["truth"], 1.8,
                                label=f"ground truth: raw (light), {cycle} s mean")]
        ylim = padded(series, 0.08, 0.1)
        lines = [Line(t_s, s[cmd_col], COLOURS["cmd"], 1.5, dashed=True, step=True,
                      label="command (solves.csv, rate-limited)"),
                 Line(*decimate(t_c, est_m, 0.02), COLOURS["est"], 1.8,
                      label=f"daemon's estimate, {cycle} s mean")]
        panels.append(Panel(title + (", daemon clock" if separate else ""), T_DAEMON, unit, xlim,
                            ylim, 2.8, lines + ([] if separate else truth_lines), run.phases))
        if separate:
            panels.append(Panel(title + ", simulator clock (not aligned)", T_SIM, unit,
                                (t_g[0], t_g[-1]), ylim, 2.8, truth_lines))
    caption = ("Commanded vs actual forward velocity and yaw rate. Actual: the daemon's "
               "estimate (control.csv) and the simulator's ground truth, both as "
               f"{run.gait_cycle_s} s moving means (one gait cycle, gaits.step_period).")
    if truth and not separate:
        caption += f" Ground truth aligned to the daemon's clock by {run.alignment}."
    elif truth:
        caption += (" The clocks could not be aligned robustly (" + run.alignment +
                    "), so the ground truth has its own panels on the simulator's clock.")
    return Figure("velocity.svg", caption, panels)


def height(run):
    truth, c = run.truth, run.control
    if not truth:
        raise NotShown("height figure: no ground_truth.csv rows")
    if run.truth_map:
        t_g, xlabel = run.rel(run.truth_map(truth["t"])), T_DAEMON
    else:
        t_g, xlabel = truth["t"], T_SIM
    zs = list(truth["z"])
    with_estimate = c and run.truth_map  # the estimate only means something on the same clock
    series = [zs] + ([c["z"]] if with_estimate else [])
    lo = min(min(x) for x in series)
    hi = max(max(x) for x in series)
    pad = 0.035 * run.config["standing_height"]  # 1 cm on a 0.285 m robot
    lines = [Line(*decimate(t_g, zs, 0.01), COLOURS["truth"], 1.6,
                  label="ground truth (simulator)")]
    if with_estimate:
        lines.append(Line(*decimate(run.rel(c["t"]), c["z"], 0.01), COLOURS["est"], 1.2,
                          dashed=True, label="daemon estimate"))
    panel = Panel("base height", xlabel, "m", (min(t_g[0], 0.0), t_g[-1]), (lo - pad, hi + pad),
                  3.2, lines, run.phases if run.truth_map else [])
    return Figure("height.svg", "Base height: ground truth, with the daemon's estimate dashed "
                  "(when the clocks are aligned).", [panel])


# ---------------------------------------------------------------- timing


def solve_times(run):
    s = run.solves
    if not s:
        raise NotShown("solve-time figure: no solves.csv rows")
    ms = s["solve_ms"]
    p50, p90, mx = percentile(ms, 50), percentile(ms, 90), max(ms)
    rate = run.solver_rate()
    nbins = 80
    # A few slow solves (a stalled VM) would squeeze the bulk into a couple of bins: the axis
    # stops short of them and the figure counts them.
    p995 = percentile(ms, 99.5)
    hi = p995 * 1.3 if mx > 1.5 * p995 else mx * 1.02
    lo = math.floor(min(ms) * 0.8 * 2) / 2  # to 0.5 ms below the fastest solve
    width = (hi - lo) / nbins
    counts = [0] * nbins
    beyond = 0
    for x in ms:
        i = int((x - lo) / width)
        if i >= nbins:
            beyond += 1
        else:
            counts[max(i, 0)] += 1
    edges = [lo + i * width for i in range(nbins + 1)]
    note = f"max {mx:.2f} ms"
    if beyond:
        note += f" ({beyond} beyond the axis)"
    panel = Panel(f"MPC solve time ({len(ms)} solves)", "solve time (ms)", "solves", (lo, hi),
                  (0.0, max(counts) * 1.1), 3.2, bars=(edges, counts),
                  markers=[Marker(p50, f"median {p50:.2f} ms", MEDIAN),
                           Marker(p90, f"p90 {p90:.2f} ms", TAIL)],
                  note=f"{note}; solver rate {rate:.1f} Hz")
    return Figure("solve_time.svg", f"Solve-time histogram: median {p50:.2f} ms, p90 "
                  f"{p90:.2f} ms, max {mx:.2f} ms; {rate:.1f} solves/s while planning.", [panel])


def lateness(run):
    c = run.control
    if not c:
        raise NotShown("lateness figure: no control.csv rows")
    lat = c["lateness_us"]
    p50, p99, mx = percentile(lat, 50), percentile(lat, 99), max(lat)
    # Log-spaced bins: the bulk sits at tens of µs, the tail of this VM at tens of ms.
    per_decade = 10
    lo_e = math.floor(math.log10(max(min(lat), 1.0)) * per_decade) / per_decade
    hi_e = math.log10(max(mx, 10.0)) + 0.15
    nbins = max(1, int(math.ceil((hi_e - lo_e) * per_decade)))
    edges = [10 ** (lo_e + i / per_decade) for i in range(nbins + 1)]
    counts = [0] * nbins
    for x in lat:
        e = math.log10(max(x, edges[0]))
        counts[min(max(int((e - lo_e) * per_decade), 0), nbins - 1)] += 1
    x_hi = lo_e + nbins / per_decade
    # Round times as ticks, denser when the axis spans few decades.
    mantissas = (1, 2, 5) if x_hi - lo_e <= 3.5 else (1, 3)
    ticks = [(m * 10 ** e, fmt_us(m * 10 ** e))
             for e in range(math.floor(lo_e), math.ceil(x_hi) + 1) for m in mantissas
             if lo_e <= math.log10(m * 10 ** e) <= x_hi]
    markers = [Marker(max(v, edges[0]), f"{name} {fmt_us(v)}", colour)
               for v, name, colour in ((p50, "p50", MEDIAN), (p99, "p99", TAIL), (mx, "max", WORST))
               if v > 0]
    panel = Panel(f"control-loop wake-up lateness ({len(lat)} ticks)", "lateness (log scale)",
                  "ticks (log scale)", (edges[0], 10 ** x_hi), (0.5, max(counts) * 2), 3.2,
                  bars=(edges, counts), markers=markers, log=True, xticks=ticks)
    return Figure("lateness.svg", f"Wake-up lateness of the 1 kHz control loop "
                  f"(clock_nanosleep to absolute deadlines): p50 {fmt_us(p50)}, p99 "
                  f"{fmt_us(p99)}, max {fmt_us(mx)}.", [panel])


# ---------------------------------------------------------------- gait


def contact_window(run):
    """(w0, w1, where): 3 s of daemon time in the middle of the steady trot, or else of
    LOCOMOTE."""
    trot = run.plateau("vx_cmd")
    if trot:
        a, b = max(trot[0], key=lambda w: w[1] - w[0])
        mid = (a + b) / 2
        return max(a, mid - 1.5), min(b, mid + 1.5), "the middle of the steady trot"
    t = run.control["t"]
    moving = [i for i, s in enumerate(run.control["state"]) if int(s) == 3]
    if not moving:
        raise NotShown("contact figure: the robot never locomoted")
    w0 = t[moving[len(moving) // 2]] - 1.5
    return w0, w0 + 3.0, "the middle of LOCOMOTE"


def contacts(run):
    c = run.control
    if not c:
        raise NotShown("contact figure: no control.csv rows")
    w0, w1, where = contact_window(run)
    t = c["t"]
    idx = [i for i, x in enumerate(t) if w0 <= x <= w1]
    if len(idx) < 2:
        raise NotShown("contact figure: no control rows in the trot window")
    tw = [t[i] - w0 for i in idx]
    masks = [int(c["contacts"][i]) for i in idx]
    # The plan's contacts at knot 0 of each solve (solves.csv), drawn behind the mask the
    # control loop used (control.csv: the schedule, confirmed by the stance torques).
    planned = None
    if run.solves:
        sidx = [i for i, x in enumerate(run.solves["t"]) if w0 <= x <= w1]
        if sidx:
            planned = ([run.solves["t"][i] - w0 for i in sidx],
                       [int(run.solves["contacts"][i]) for i in sidx])
    lanes, duties, planned_duties = [], [], []
    for f, name in enumerate(run.feet):
        on = [(m >> f) & 1 == 1 for m in masks]
        duties.append(sum(on) / len(on))
        planned_runs = []
        if planned:
            p_on = [(m >> f) & 1 == 1 for m in planned[1]]
            planned_duties.append(sum(p_on) / len(p_on))
            planned_runs = runs(planned[0], p_on)
        lanes.append(Lane(name, runs(tw, on), planned_runs))
    summary = "in contact: " + ", ".join(f"{n} {100 * d:.0f} %" for n, d in zip(run.feet, duties))
    if planned_duties:
        summary += "; planned: " + ", ".join(
            f"{n} {100 * d:.0f} %" for n, d in zip(run.feet, planned_duties))
    panel = Panel(f"contact schedule, 3 s from {where}",
                  f"t (s) from {w0 - run.t0:.2f} s after the daemon's first tick", "",
                  (0.0, tw[-1]), (0.0, 4.0), 2.8, lanes=lanes, footnote="Time " + summary)
    return Figure("contacts.svg", "Gait diagram of the four feet, 3 s of trot: the contact mask "
                  "the control loop used (the gait schedule, confirmed by the stance torques) "
                  "over the plan's contacts. Time " + summary +
                  f" (gaits.duty_factor {config_text(run.config, 'duty_factor')}).", [panel])

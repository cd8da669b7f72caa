"""Draws figures.py's descriptions as SVG files with matplotlib.

Importing this module fails with ImportError when matplotlib is not installed; the report then
goes on without figures.
"""
import matplotlib

matplotlib.use("Agg")  # files only, no display
from matplotlib.figure import Figure  # noqa: E402 (after the backend is chosen)
from matplotlib.patches import Patch  # noqa: E402
from matplotlib.ticker import FuncFormatter, NullFormatter, NullLocator  # noqa: E402
from matplotlib.transforms import ScaledTranslation, blended_transform_factory  # noqa: E402

from .figures import COLOURS  # noqa: E402

WIDTH_IN = 9.0
STYLE = {
    "svg.fonttype": "none",  # text stays text: smaller files, and searchable
    "svg.hashsalt": "quadmpc-demo-report",  # the same ids on every run: regenerating is no diff
    "font.size": 9,
    "axes.edgecolor": "#888888",
    "axes.titlesize": 10,
    "axes.titleweight": "bold",
    "axes.titlelocation": "left",
    "grid.color": "#eeeeee",
    "legend.fontsize": 8.5,
    "legend.frameon": False,
}
PHASE_SHADES = ("#4a90d9", "#888888")  # alternate, so neighbouring phases stay apart
# Labels that do not fit in these fractions of the axis width are left out, or go left of their
# line at the right edge.
PHASE_LABEL_MIN_WIDTH = 0.04
MARKER_LABEL_FLIP_AT = 0.88


def save(figure, path):
    """Draws the figures.Figure into the SVG file `path`."""
    with matplotlib.rc_context(STYLE):
        fig = Figure(figsize=(WIDTH_IN, sum(p.height_in for p in figure.panels)),
                     layout="constrained")
        axes = fig.subplots(len(figure.panels), 1, squeeze=False,
                            height_ratios=[p.height_in for p in figure.panels])[:, 0]
        for ax, panel in zip(axes, figure.panels):
            draw_panel(fig, ax, panel)
        fig.savefig(path, format="svg", metadata={"Date": None})


def draw_panel(fig, ax, panel):
    frame(ax, panel)
    shade_phases(ax, panel.phases)
    if panel.bars:
        histogram(ax, *panel.bars)
    gait_lanes(ax, panel.lanes)
    for line in panel.lines:
        draw_line(ax, line)
    for row, marker in enumerate(panel.markers):
        draw_marker(ax, marker, row)
    legend_below(fig, ax, panel)


def widened(lim):
    """matplotlib refuses an empty range (one sample, a constant): give it a unit."""
    lo, hi = lim
    return (lo, hi) if hi > lo else (lo - 0.5, lo + 0.5)


def frame(ax, panel):
    if panel.log:
        ax.set_xscale("log")
        ax.set_yscale("log")
        # Counts as plain numbers (1, 10, 100), not powers of ten.
        ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
        ax.yaxis.set_minor_formatter(NullFormatter())
    ax.set_xlim(*widened(panel.xlim))
    ax.set_ylim(*widened(panel.ylim))
    if panel.xticks is not None:
        ax.xaxis.set_minor_locator(NullLocator())
        ax.set_xticks([v for v, _ in panel.xticks], [label for _, label in panel.xticks])
    ax.grid(True, linewidth=0.8)
    ax.set_axisbelow(True)
    ax.set_title(panel.title)
    if panel.note:
        ax.set_title(panel.note, loc="right", fontweight="normal", fontsize=9)
    ax.set_xlabel(panel.xlabel)
    ax.set_ylabel(panel.ylabel)


def shade_phases(ax, phases):
    x0, x1 = ax.get_xlim()
    at_bottom = blended_transform_factory(ax.transData, ax.transAxes)
    for i, (start, end, name) in enumerate(phases):
        a, b = max(start, x0), min(end, x1)
        if b <= a:
            continue
        ax.axvspan(a, b, color=PHASE_SHADES[i % 2], alpha=0.07, linewidth=0)
        if (b - a) / (x1 - x0) > PHASE_LABEL_MIN_WIDTH:
            ax.text((a + b) / 2, 0.03, name, transform=at_bottom, ha="center", va="bottom",
                    fontsize=8, color="#555555")


def histogram(ax, edges, counts):
    filled = [(lo, hi - lo, c) for lo, hi, c in zip(edges, edges[1:], counts) if c > 0]
    ax.bar([lo for lo, _, _ in filled], [c for _, _, c in filled],
           width=[w for _, w, _ in filled], align="edge", color=COLOURS["fill"],
           edgecolor="white", linewidth=0.4)


def gait_lanes(ax, lanes):
    """Foot f's row is centred on y = f, foot 0 on top: the plan behind, wide and light; the
    control loop's mask in front, narrow and dark."""
    if not lanes:
        return
    for f, lane in enumerate(lanes):
        ax.broken_barh([(a, b - a) for a, b in lane.planned], (f - 5 / 12, 10 / 12),
                       color=COLOURS["fill"], linewidth=0)
        ax.broken_barh([(a, b - a) for a, b in lane.actual], (f - 0.25, 0.5),
                       color=COLOURS["contact"], linewidth=0)
    ax.set_ylim(len(lanes) - 0.5, -0.5)
    ax.set_yticks(range(len(lanes)), [lane.name for lane in lanes])
    ax.tick_params(axis="y", length=0)
    ax.grid(False, axis="y")


def draw_line(ax, line):
    style = {"color": line.colour, "linewidth": line.width, "alpha": line.alpha,
             "linestyle": "--" if line.dashed else "-", "label": line.label or None}
    if line.step:
        ax.step(line.t, line.y, where="post", **style)
    else:
        ax.plot(line.t, line.y, **style)


def draw_marker(ax, marker, row):
    """Rows keep the labels of close markers apart; near the right edge a label goes left."""
    ax.axvline(marker.x, color=marker.colour, linestyle="--", linewidth=1)
    x_fraction = ax.transAxes.inverted().transform(ax.transData.transform((marker.x, 1)))[0]
    left = x_fraction > MARKER_LABEL_FLIP_AT
    ax.annotate(marker.label, (marker.x, 1), xycoords=("data", "axes fraction"),
                xytext=(-3 if left else 3, -3 - 11 * row), textcoords="offset points",
                ha="right" if left else "left", va="top", fontsize=8, color=marker.colour)


def legend_below(fig, ax, panel):
    """One row under the x axis's label, so it never hides the data; the footnote under it."""
    handles, labels = ax.get_legend_handles_labels()
    lanes = panel.lanes
    if lanes:
        handles.append(Patch(color=COLOURS["contact"]))
        labels.append("control loop's contact mask (control.csv)")
        if any(lane.planned for lane in lanes):
            handles.append(Patch(color=COLOURS["fill"]))
            labels.append("planned, knot 0 of each solve (solves.csv)")
    below_label = ax.transAxes + ScaledTranslation(0, -0.45, fig.dpi_scale_trans)
    if handles:
        ax.legend(handles, labels, loc="upper left", bbox_to_anchor=(0, 0),
                  bbox_transform=below_label, ncol=len(handles), borderaxespad=0,
                  handlelength=2.5, columnspacing=2.0)
    if panel.footnote:
        ax.text(0, 0, panel.footnote, transform=below_label + ScaledTranslation(
            0, -0.22, fig.dpi_scale_trans), ha="left", va="top", fontsize=8.5)

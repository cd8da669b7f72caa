"""Puts the simulator's ground truth on the daemon's clock.

The daemon stamps CLOCK_MONOTONIC; the simulator counts simulated seconds from its own start,
and after a stall of the machine the simulated world pauses instead of catching up, so its
clock falls behind. DIR/sim_clock.csv says by how much, exactly: its rows are (simulated t,
CLOCK_MONOTONIC at that t), one at the start and one per pause.

A run without that file (an older simulator) falls back on the motion: both clocks see the
same trunk move: the daemon's estimate of the base height
and the simulator's true height rise together during the stand-up and fall together during the
sit-down. The offset is the shift that best overlays the two height curves (least squares,
each curve minus its own mean, so the estimator's bias does not matter) around each event.
"""
import bisect
import math

from .signals import interp, mean


def best_shift(t_est, z_est, t_sim, z_sim, window, guess, search=1.5, step=0.005):
    lo, hi = window
    grid = [lo + i * 0.01 for i in range(int((hi - lo) / 0.01) + 1)]
    ze = interp(t_est, z_est, grid)
    me = mean(ze)
    best = (math.inf, None)
    for n in range(int(2 * search / step) + 1):
        shift = guess - search + n * step
        zs = interp(t_sim, z_sim, [g - shift for g in grid])
        ms = mean(zs)
        err = mean([(a - me - (b - ms)) ** 2 for a, b in zip(ze, zs)])
        if err < best[0]:
            best = (err, shift)
    err, shift = best
    # How much of the height change the overlay explains: 1 is a perfect fit.
    var = mean([(a - me) ** 2 for a in ze])
    fit = 1.0 - err / var if var > 0 else 0.0
    return shift, fit, math.sqrt(err)


def clock_from_sim(sim_clock):
    """The exact map from the simulator's pause record, or None without one."""
    if not sim_clock or not sim_clock.get("t"):
        return None
    ts, wall = sim_clock["t"], sim_clock["monotonic_s"]

    def mapping(xs):
        out = []
        for x in xs:
            i = max(0, bisect.bisect_right(ts, x) - 1)
            out.append(wall[i] + (x - ts[i]))
        return out

    pauses = len(ts) - 1
    paused = (wall[-1] - ts[-1]) - (wall[0] - ts[0])
    return mapping, (f"the simulator's clock record (sim_clock.csv: {pauses} machine stalls "
                     f"paused the simulated world for {paused:.2f} s in all)")


def align_clocks(control, truth, sim_clock=None):
    """Returns (map sim t -> daemon t, description) or (None, why not)."""
    exact = clock_from_sim(sim_clock)
    if exact:
        return exact
    if control is None or truth is None:
        return None, "no control record or no ground truth"
    t, st, z = control["t"], control["state"], control["z"]
    anchors = []
    for state, name in ((1, "stand-up"), (4, "sit-down")):
        idx = next((i for i, s in enumerate(st) if int(s) == state), None)
        if idx is None:
            continue
        t_event = t[idx]
        window = (t_event - 0.2, t_event + 2.8)
        if anchors:  # the sit-down: near the stand-up's offset (stalls add up to well under 1 s)
            shift, fit, rms = best_shift(t, z, truth["t"], truth["z"], window, anchors[0][1], 1.0,
                                         0.002)
        else:
            # The simulator started before the daemon's first tick (tools/demo starts it first),
            # within the 30 s before it: search there coarsely, then refine.
            shift, _, _ = best_shift(t, z, truth["t"], truth["z"], window, t[0] - 15.0, 15.5, 0.02)
            shift, fit, rms = best_shift(t, z, truth["t"], truth["z"], window, shift, 0.05, 0.002)
        anchors.append((t_event, shift, fit, name, rms))
    good = [a for a in anchors if a[2] > 0.8]
    if not good:
        fits = ", ".join(f"{a[3]} fit {a[2]:.2f}" for a in anchors) or "no stand-up recorded"
        return None, f"the height curves do not overlay ({fits})"
    if len(good) == 1:
        a = good[0]
        return (lambda ts: [x + a[1] for x in ts]), (
            f"one anchor, the {a[3]} (the heights overlay to {1e3 * a[4]:.1f} mm rms)")
    (t1, s1, _, _, r1), (t2, s2, _, _, r2) = good[0], good[1]

    def mapping(ts):
        # Offset linear in daemon time between the anchors, constant outside them.
        out = []
        for x in ts:
            guess = x + s1
            a = min(max((guess - t1) / (t2 - t1), 0.0), 1.0)
            out.append(x + s1 + a * (s2 - s1))
        return out

    return mapping, (
        f"overlaying the true and estimated base height at two anchors, the stand-up and the "
        f"sit-down (to {1e3 * r1:.1f} and {1e3 * r2:.1f} mm rms); their offsets differ by "
        f"{1e3 * (s2 - s1):+.0f} ms (the simulator's clock skipping a stall, and the estimator's "
        f"lag), interpolated linearly in between")

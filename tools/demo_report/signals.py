"""The arithmetic on the recorded signals: statistics, frames, smoothing, resampling."""
import bisect
import math


def percentile(xs, p):
    if not xs:
        return float("nan")
    s = sorted(xs)
    k = (len(s) - 1) * p / 100.0
    lo = math.floor(k)
    hi = min(lo + 1, len(s) - 1)
    return s[lo] + (s[hi] - s[lo]) * (k - lo)


def mean(xs):
    return sum(xs) / len(xs) if xs else float("nan")


def yaw_of(qx, qy, qz, qw):
    return math.atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))


def heading_velocity(cols):
    """Forward velocity in the heading frame (yaw only), from world-frame vx, vy."""
    out = []
    for qx, qy, qz, qw, vx, vy in zip(cols["qx"], cols["qy"], cols["qz"], cols["qw"], cols["vx"],
                                      cols["vy"]):
        yaw = yaw_of(qx, qy, qz, qw)
        out.append(math.cos(yaw) * vx + math.sin(yaw) * vy)
    return out


def world_yaw_rate_from_body(cols):
    """The world z component of the base-frame angular velocity (ground truth's wx..wz)."""
    out = []
    for qx, qy, qz, qw, wx, wy, wz in zip(cols["qx"], cols["qy"], cols["qz"], cols["qw"],
                                          cols["wx"], cols["wy"], cols["wz"]):
        r20 = 2.0 * (qx * qz - qw * qy)
        r21 = 2.0 * (qy * qz + qw * qx)
        r22 = 1.0 - 2.0 * (qx * qx + qy * qy)
        out.append(r20 * wx + r21 * wy + r22 * wz)
    return out


def yaw_rate_from_orientation(t, cols, span=0.05):
    """Differentiates the unwrapped yaw of the orientation over about `span` seconds (the control
    record has no angular velocity column)."""
    yaw = [yaw_of(*q) for q in zip(cols["qx"], cols["qy"], cols["qz"], cols["qw"])]
    for i in range(1, len(yaw)):  # unwrap
        d = yaw[i] - yaw[i - 1]
        yaw[i] -= round(d / (2 * math.pi)) * 2 * math.pi
    out, j, k = [], 0, 0
    for i, ti in enumerate(t):
        while t[j] < ti - span / 2:
            j += 1
        while k + 1 < len(t) and t[k + 1] <= ti + span / 2:
            k += 1
        out.append((yaw[k] - yaw[j]) / (t[k] - t[j]) if t[k] > t[j] else 0.0)
    return out


def moving_mean(t, y, window):
    """Centred moving mean over `window` seconds (prefix sums; t ascending)."""
    prefix = [0.0]
    for v in y:
        prefix.append(prefix[-1] + v)
    out, j, k = [], 0, 0
    for ti in t:
        while t[j] < ti - window / 2:
            j += 1
        while k < len(t) and t[k] <= ti + window / 2:
            k += 1
        out.append((prefix[k] - prefix[j]) / max(k - j, 1))
    return out


def decimate(t, y, step):
    """One point every `step` seconds (the first of each bin), to keep the SVGs small."""
    ot, oy, next_t = [], [], -math.inf
    for ti, yi in zip(t, y):
        if ti >= next_t:
            ot.append(ti)
            oy.append(yi)
            next_t = ti + step
    return ot, oy


def interp(t, y, at):
    """Linear interpolation of the samples (t ascending) at each time in `at` (clamped)."""
    out = []
    for x in at:
        j = bisect.bisect_right(t, x)
        if j == 0:
            out.append(y[0])
        elif j >= len(t):
            out.append(y[-1])
        else:
            a = (x - t[j - 1]) / (t[j] - t[j - 1])
            out.append(y[j - 1] + a * (y[j] - y[j - 1]))
    return out


def runs(t, flags):
    """(start, end) times of the runs where flags is true."""
    out, start = [], None
    for i, f in enumerate(flags):
        if f and start is None:
            start = t[i]
        elif not f and start is not None:
            out.append((start, t[i]))
            start = None
    if start is not None:
        out.append((start, t[-1]))
    return out

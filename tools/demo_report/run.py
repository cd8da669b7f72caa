"""One demo run as the report sees it: its records, on one time axis."""
import os
import re

from .clocks import align_clocks
from .inputs import read_csv, read_phases, read_text
from .signals import runs

# Names of the feet when the config does not give them: bit f of the contact mask is foot f.
DEFAULT_FEET = ["foot 0", "foot 1", "foot 2", "foot 3"]


class Run:
    def __init__(self, directory, config):
        self.dir = directory
        self.config = config  # inputs.read_config's dict; has standing_height and step_period
        self.feet = config.get("feet", DEFAULT_FEET)
        # One gait cycle (gaits.step_period): the window of the moving means.
        self.gait_cycle_s = round(config["step_period"], 3)
        self.control = read_csv(os.path.join(directory, "control.csv"))
        self.solves = read_csv(os.path.join(directory, "solves.csv"))
        self.truth = read_csv(os.path.join(directory, "ground_truth.csv"))
        self.sim_clock = read_csv(os.path.join(directory, "sim_clock.csv"))
        self.phase_marks = read_phases(os.path.join(directory, "phases.csv"))
        self.daemon_log = read_text(os.path.join(directory, "quadmpcd.log"))
        self.sim_log = read_text(os.path.join(directory, "sim.log"))
        self.failures = read_text(os.path.join(directory, "failures.txt")).strip().splitlines()
        # The report's time axis: seconds since the daemon's first control tick.
        self.t0 = self.control["t"][0] if self.control else (
            self.solves["t"][0] if self.solves else 0.0)
        self.phases = []  # (start, end, name) on the report's axis
        end = self.control["t"][-1] if self.control else self.t0
        for i, (t, name, _) in enumerate(self.phase_marks):
            t_next = self.phase_marks[i + 1][0] if i + 1 < len(self.phase_marks) else end
            self.phases.append((t - self.t0, t_next - self.t0, name))
        self.truth_map, self.alignment = (None, "")
        if self.truth:
            self.truth_map, self.alignment = align_clocks(self.control, self.truth,
                                                          self.sim_clock)

    def rel(self, ts):
        return [x - self.t0 for x in ts]

    # ---- windows of steady motion, from the commands the solver used

    def plateau(self, column, skip=2.0):
        """Where the command `column` sat at its extreme (within 2 % of it): ([(start, end)] in
        daemon time, each stretch minus its first `skip` seconds (acceleration and settling),
        the extreme, how many stretches there were). A command that leaves its plateau mid-phase
        (a velocity command older than commands.velocity_timeout_s decays to zero: a stalled
        machine delays them) splits it into stretches."""
        if not self.solves:
            return None
        vals = self.solves[column]
        extreme = max(vals, key=abs)
        if abs(extreme) < 1e-3:
            return None
        on = [abs(v - extreme) <= 0.02 * abs(extreme) for v in vals]
        stretches = [(a, b) for a, b in runs(self.solves["t"], on) if b - a > 0.2]
        spans = [(a + skip, b) for a, b in stretches if b - a > skip + 1.0]
        if not spans:
            return None
        return spans, extreme, len(stretches)

    def solver_rate(self):
        s = self.solves
        if not s or len(s["t"]) < 2:
            return 0.0
        # Over the stretches where the planner ran: gaps over 0.5 s are times it idled (OFF,
        # SIT_DOWN), not slow solves.
        t = s["t"]
        busy = sum(b - a for a, b in zip(t, t[1:]) if b - a < 0.5)
        return (len(t) - 1) / busy if busy > 0 else 0.0

    def transitions(self):
        found = re.findall(r"safety: (\w+) -> (\w+) \(([^)]*)\)(?:: (.*))?", self.daemon_log)
        refused = re.findall(r"safety: (\w+) refused: (.*)", self.daemon_log)
        return found, refused

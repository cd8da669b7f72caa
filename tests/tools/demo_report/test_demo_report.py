"""tools/demo-report on a small synthetic demo run whose numbers are known by construction.

    python3 tests/tools/demo_report/test_demo_report.py

The run is 8 s of daemon time at 100 Hz (a tenth of quadmpcd's rate), with a simulator whose
clock paused once: stand up, walk at a constant speed, sit down. The test writes the files
tools/demo leaves (config.yaml, control.csv, solves.csv, ground_truth.csv, sim_clock.csv,
phases.csv, quadmpcd.log, sim.log), runs the script as a subprocess with this interpreter, and
checks the report's numbers against values it derives from its own data, and that every figure
README.md links is an SVG with drawn paths. A second run, with matplotlib made unimportable,
must still write the numbers and exit 0. Needs matplotlib (Debian: python3-matplotlib).
"""
import importlib.util
import os
import re
import statistics
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
SCRIPT = os.path.join(REPO, "tools", "demo-report")
SVG = "{http://www.w3.org/2000/svg}"  # ElementTree's prefix of the SVG namespace
FIGURES = ["velocity.svg", "height.svg", "solve_time.svg", "lateness.svg", "contacts.svg"]
NO_MATPLOTLIB_MESSAGE = ("demo-report: matplotlib not found (apt-get install python3-matplotlib); "
                         "writing the report without figures")

# ---------------------------------------------------------------- the synthetic run

T0 = 1000.0  # CLOCK_MONOTONIC of the daemon's first control tick
CONTROL_HZ = 100
CONTROL_ROWS = 801  # 8 s
SOLVE_DT = 0.05  # 20 Hz, from T0 + 1 s
SOLVE_ROWS = 141  # 7 s
FEET = ["FL_toe", "FR_toe", "HL_toe", "HR_toe"]
STEP_PERIOD = 0.4
# The daemon's states (safety machine numbering): OFF, STAND_UP, STAND, LOCOMOTE, SIT_DOWN, from
# these daemon times on.
STATES = [(T0, 0), (T0 + 1.0, 1), (T0 + 2.0, 2), (T0 + 3.0, 3), (T0 + 7.0, 4)]
WALK = (T0 + 3.0, T0 + 7.0)
# The forward speed command's plateau, solves [40, 116): T0 + 3.0 to T0 + 6.8. The report
# measures from 2 s after it began.
VX_CMD = 0.25
COMMAND_ON = range(40, 116)
STEADY = (T0 + 5.0, T0 + 6.8)
VX_ESTIMATED = 0.25
VX_TRUE = 0.20
TRUE_MOTION_ENDS = T0 + 7.2  # a little after the steady window: a clock error shows up
# The simulator started 2 s before the daemon and its world paused 0.5 s at simulated t = 5 s.
SIM_START = T0 - 2.0
SIM_PAUSE_AT, SIM_PAUSE_S = 5.0, 0.5
TRUTH_HZ = 100
TRUTH_ROWS = 1001  # 10 s simulated

CONFIG_YAML = f"""\
buses:
  - name: busA
robot:
  feet: [{", ".join(FEET)}]
  standing_pose:
    base_position: [0.0, 0.0, 0.30]
gaits:
  step_period: {STEP_PERIOD}
  duty_factor: 0.5
  body_height: 0.29
solver:
  rate_hz: 20
"""

SAFETY_LOG = """\
[2026-01-01 00:00:01.000] [quadmpcd] [info] safety: OFF -> STAND_UP (operator request): stand up
[2026-01-01 00:00:02.000] [quadmpcd] [info] safety: STAND_UP -> STAND (stand-up complete): standing
[2026-01-01 00:00:03.000] [quadmpcd] [info] safety: STAND -> LOCOMOTE (operator request): locomote
[2026-01-01 00:00:07.000] [quadmpcd] [info] safety: LOCOMOTE -> SIT_DOWN (operator request): sit
"""
SIM_SUMMARY = ("1001 steps, 10.000 s simulated in 10.500 s (real-time factor 0.95), 0 late steps, "
               "1 machine stalls paused the world for 0.500 s")
PHASES = [(T0 + 1.0, "stand", "quadmpc-ctl stand"),
          (T0 + 3.0, "walk", "quadmpc-ctl walk --vx 0.25"),
          (T0 + 7.0, "sit", "quadmpc-ctl sit")]


def state_at(t):
    return [s for start, s in STATES if t >= start][-1]


def base_height(t):
    """Sitting at 6 cm, up to 30 cm in 1 s, bobbing 28-29 cm while walking, down in 1 s."""
    if t < T0 + 1.0:
        return 0.06
    if t < T0 + 2.0:
        return 0.06 + 0.24 * (t - T0 - 1.0)
    if t < WALK[0]:
        return 0.30
    if t < WALK[1]:
        return 0.28 if int(t * 10) % 2 else 0.29
    return max(0.06, 0.29 - 0.23 * (t - WALK[1]))


def control_time(i):
    return T0 + i / CONTROL_HZ


def contact_mask(i):
    """While walking: foot 0 always down, foot 1 never, feet 2 and 3 taking turns every 0.2 s;
    all four down otherwise."""
    if state_at(control_time(i)) != 3:
        return 15
    return 1 | (4 if (i // 20) % 2 == 0 else 8)


def lateness_us(i):
    """20.0 ... 100.0 µs in steps of 0.1, shuffled (100 is coprime with the 801 rows)."""
    return 20.0 + 0.1 * ((i * 100) % CONTROL_ROWS)


def solve_time_ms(j):
    """0.50 ... 7.50 ms in steps of 0.05, shuffled (37 is coprime with the 141 rows)."""
    return 0.5 + 0.05 * ((j * 37) % SOLVE_ROWS)


def sim_to_monotonic(s):
    return SIM_START + s + (SIM_PAUSE_S if s >= SIM_PAUSE_AT else 0.0)


def write_csv(path, header, rows):
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for row in rows:
            f.write(",".join(row) + "\n")


def write_control(directory):
    rows = []
    for i in range(CONTROL_ROWS):
        t = control_time(i)
        vx = VX_ESTIMATED if WALK[0] <= t <= WALK[1] else 0.0
        rows.append([f"{t:.6f}", f"{lateness_us(i):.1f}", str(state_at(t)), str(contact_mask(i)),
                     "0", "0", f"{base_height(t):.4f}", f"{vx}", "0", "0", "0", "0", "0", "1"])
    write_csv(os.path.join(directory, "control.csv"),
              ["t", "lateness_us", "state", "contacts", "x", "y", "z", "vx", "vy", "vz", "qx",
               "qy", "qz", "qw"], rows)


def write_solves(directory):
    rows = []
    for j in range(SOLVE_ROWS):
        vx_cmd = VX_CMD if j in COMMAND_ON else 0.0
        rows.append([f"{T0 + 1.0 + SOLVE_DT * j:.6f}", str(j + 1), f"{solve_time_ms(j):.2f}",
                     str(vx_cmd), "0", "0", "15"])
    write_csv(os.path.join(directory, "solves.csv"),
              ["t", "seq", "solve_ms", "vx_cmd", "vy_cmd", "yaw_rate_cmd", "contacts"], rows)


def write_ground_truth(directory):
    rows = []
    for k in range(TRUTH_ROWS):
        s = k / TRUTH_HZ
        mono = sim_to_monotonic(s)
        vx = VX_TRUE if WALK[0] <= mono <= TRUE_MOTION_ENDS else 0.0
        rows.append([f"{s:.6f}", "0", "0", f"{base_height(mono):.4f}", "0", "0", "0", "1",
                     f"{vx}", "0", "0", "0", "0", "0"])
    write_csv(os.path.join(directory, "ground_truth.csv"),
              ["t", "x", "y", "z", "qx", "qy", "qz", "qw", "vx", "vy", "vz", "wx", "wy", "wz"],
              rows)
    write_csv(os.path.join(directory, "sim_clock.csv"), ["t", "monotonic_s"],
              [["0.000000", f"{SIM_START:.6f}"],
               [f"{SIM_PAUSE_AT:.6f}", f"{sim_to_monotonic(SIM_PAUSE_AT):.6f}"]])


def write_run(directory):
    with open(os.path.join(directory, "config.yaml"), "w") as f:
        f.write(CONFIG_YAML)
    write_control(directory)
    write_solves(directory)
    write_ground_truth(directory)
    with open(os.path.join(directory, "phases.csv"), "w") as f:
        f.write("t,phase,command\n")
        for t, name, command in PHASES:
            f.write(f'{t:.3f},{name},"{command}"\n')
    with open(os.path.join(directory, "quadmpcd.log"), "w") as f:
        f.write(SAFETY_LOG)
    with open(os.path.join(directory, "sim.log"), "w") as f:
        f.write(f"quadmpc-sim: {SIM_SUMMARY}\n")


def run_report(args, extra_env=None):
    env = dict(os.environ, **(extra_env or {}))
    return subprocess.run([sys.executable, SCRIPT] + args, capture_output=True, text=True,
                          env=env, timeout=120)


def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


def no_matplotlib(directory):
    """A PYTHONPATH with a module named matplotlib ahead of the installed one, that fails to
    import."""
    blocker = os.path.join(directory, "no-matplotlib")
    os.makedirs(blocker, exist_ok=True)
    with open(os.path.join(blocker, "matplotlib.py"), "w") as f:
        f.write('raise ImportError("matplotlib made unimportable by the test")\n')
    return blocker


def linked_figures(readme):
    return re.findall(r"!\[[^\]]*\]\(([^)]+)\)", readme)


# ---------------------------------------------------------------- the tests


class ReportNumbers(unittest.TestCase):
    """One report of the synthetic run, with matplotlib; each test checks one part of it."""

    @classmethod
    def setUpClass(cls):
        if importlib.util.find_spec("matplotlib") is None:
            raise RuntimeError(f"{sys.executable} cannot import matplotlib: the figures need it "
                               "(apt-get install python3-matplotlib, and run this test with the "
                               "python3 that package serves)")
        cls.scratch = tempfile.TemporaryDirectory(prefix="demo-report-test-")
        cls.dir = cls.scratch.name
        write_run(cls.dir)
        cls.result = run_report([cls.dir])
        cls.readme = read(os.path.join(cls.dir, "README.md"))

    @classmethod
    def tearDownClass(cls):
        cls.scratch.cleanup()

    def test_exits_zero_with_nothing_left_out(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        self.assertNotIn("## Not shown", self.readme)

    def test_lists_the_phases_on_the_daemons_clock(self):
        for t, name, command in PHASES:
            self.assertIn(f"- {t - T0:6.1f} s  **{name}**: `{command}`", self.readme)

    def test_forward_speed_estimated_and_true_over_the_steady_window(self):
        seconds = STEADY[1] - STEADY[0]
        self.assertIn(f"- **Forward speed** over {seconds:.1f} s of steady command (from 2 s "
                      f"after it reached {VX_CMD:.2f} m/s): mean {VX_ESTIMATED:.3f} m/s "
                      f"estimated, **{VX_TRUE:.3f} m/s true**, command {VX_CMD:.2f} m/s.",
                      self.readme)

    def test_no_yaw_rate_command(self):
        self.assertIn("- **Yaw rate**: no steady yaw rate command in solves.csv.", self.readme)

    def test_base_height_over_the_run_and_while_the_mpc_drove(self):
        self.assertIn("- **Base height** (ground truth): 0.060 … 0.300 m over the run; "
                      "0.280 … 0.290 m while the MPC drove", self.readme)

    def test_solver_statistics(self):
        ms = sorted(solve_time_ms(j) for j in range(SOLVE_ROWS))
        rank_90 = 0.9 * (SOLVE_ROWS - 1)
        self.assertEqual(rank_90, int(rank_90))  # so p90 is a sample, no interpolation
        self.assertIn(f"- **Solver**: {SOLVE_ROWS} solves, solve time median "
                      f"{statistics.median(ms):.2f} ms, p90 {ms[int(rank_90)]:.2f} ms, max "
                      f"{ms[-1]:.2f} ms; rate {1 / SOLVE_DT:.1f} Hz while planning "
                      "(solver.rate_hz 20).", self.readme)

    def test_control_loop_lateness_and_ticks(self):
        lat = sorted(lateness_us(i) for i in range(CONTROL_ROWS))
        rank_99 = 0.99 * (CONTROL_ROWS - 1)
        self.assertEqual(rank_99, int(rank_99))
        span = (CONTROL_ROWS - 1) / CONTROL_HZ
        self.assertIn(f"- **Control loop**: wake-up lateness p50 {statistics.median(lat):.0f} µs, "
                      f"p99 {lat[int(rank_99)]:.0f} µs, max {lat[-1]:.0f} µs; {CONTROL_ROWS} "
                      f"ticks recorded over {span:.1f} s ({round(span * 1000) + 1} expected at "
                      "1 kHz, the rest were missed deadlines or dropped records).", self.readme)

    def test_safety_transitions_from_the_log(self):
        self.assertIn("- **Safety transitions** (4, from quadmpcd.log):", self.readme)
        self.assertIn("  - STAND → LOCOMOTE (operator request): locomote", self.readme)
        self.assertIn("  - no fault: the robot never went to DAMPING.", self.readme)

    def test_simulator_summary(self):
        self.assertIn(f"- **Simulator**: {SIM_SUMMARY}.", self.readme)

    def test_ground_truth_aligned_by_the_sim_clock_record(self):
        self.assertIn("Ground truth aligned to the daemon's clock by the simulator's clock record "
                      f"(sim_clock.csv: 1 machine stalls paused the simulated world for "
                      f"{SIM_PAUSE_S:.2f} s in all).", self.readme)

    def test_contact_duties_in_the_middle_of_the_steady_walk(self):
        # 3 s around the middle of the steady window, cut to the window: all of it here.
        rows = [i for i in range(CONTROL_ROWS) if STEADY[0] <= control_time(i) <= STEADY[1]]
        duties = [sum((contact_mask(i) >> f) & 1 for i in rows) / len(rows) for f in range(4)]
        in_contact = ", ".join(f"{name} {100 * d:.0f} %" for name, d in zip(FEET, duties))
        planned = ", ".join(f"{name} 100 %" for name in FEET)
        self.assertIn(f"Time in contact: {in_contact}; planned: {planned} (gaits.duty_factor 0.5)",
                      self.readme)
        self.assertNotEqual(duties[2], duties[3])  # the feet that take turns are told apart

    def test_links_every_figure_once(self):
        self.assertEqual(sorted(linked_figures(self.readme)), sorted(FIGURES))

    def test_every_linked_figure_is_an_svg_with_drawn_paths(self):
        for name in linked_figures(self.readme):
            with self.subTest(figure=name):
                root = ET.parse(os.path.join(self.dir, name)).getroot()
                self.assertEqual(root.tag, f"{SVG}svg")
                paths = root.findall(f".//{SVG}path")
                # Axes, ticks and at least a few series or bars.
                self.assertGreater(len(paths), 20)

    def test_solve_time_figure_labels_its_statistics(self):
        ms = sorted(solve_time_ms(j) for j in range(SOLVE_ROWS))
        svg = ET.parse(os.path.join(self.dir, "solve_time.svg")).getroot()
        texts = {"".join(t.itertext()).strip() for t in svg.iter(f"{SVG}text")}
        self.assertIn(f"MPC solve time ({SOLVE_ROWS} solves)", texts)
        self.assertIn(f"median {statistics.median(ms):.2f} ms", texts)


class ReportVideo(unittest.TestCase):
    """tools/demo's video (quadmpc-video) is linked from the index, with its poster."""

    def test_links_the_video_with_its_poster_when_there_is_one(self):
        with tempfile.TemporaryDirectory(prefix="demo-report-test-") as run_dir:
            write_run(run_dir)
            run_report([run_dir], {"PYTHONPATH": no_matplotlib(run_dir)})
            self.assertNotIn("demo.mp4", read(os.path.join(run_dir, "README.md")))
            for name in ("demo.mp4", "demo.png"):
                with open(os.path.join(run_dir, name), "wb") as f:
                    f.write(b"not really a video")
            result = run_report([run_dir], {"PYTHONPATH": no_matplotlib(run_dir)})
            self.assertEqual(result.returncode, 0, result.stderr)
            readme = read(os.path.join(run_dir, "README.md"))
            self.assertIn("## Video\n\n[![the session: demo.mp4](demo.png)](demo.mp4)\n", readme)
            self.assertIn("- `demo.mp4`: quadmpc-video", readme)


class ReportWithoutMatplotlib(unittest.TestCase):
    def test_writes_the_numbers_and_exits_zero(self):
        with tempfile.TemporaryDirectory(prefix="demo-report-test-") as scratch:
            run_dir = os.path.join(scratch, "run")
            os.mkdir(run_dir)
            write_run(run_dir)
            result = run_report([run_dir], {"PYTHONPATH": no_matplotlib(scratch)})
            self.assertEqual(result.returncode, 0, result.stderr)
            self.assertEqual(result.stderr.strip().splitlines(), [NO_MATPLOTLIB_MESSAGE])
            readme = read(os.path.join(run_dir, "README.md"))
            self.assertIn(f"{SOLVE_ROWS} solves, solve time median", readme)
            self.assertIn(f"mean {VX_ESTIMATED:.3f} m/s estimated", readme)
            self.assertEqual(linked_figures(readme), [])
            self.assertEqual([f for f in os.listdir(run_dir) if f.endswith(".svg")], [])


class CommandLine(unittest.TestCase):
    def test_usage_errors_exit_two(self):
        self.assertEqual(run_report([]).returncode, 2)
        with tempfile.TemporaryDirectory() as scratch:
            self.assertEqual(run_report([os.path.join(scratch, "missing")]).returncode, 2)
            # A directory without config.yaml and no --config: the report cannot label itself.
            self.assertEqual(run_report([scratch]).returncode, 2)

    def test_help_exits_zero(self):
        self.assertEqual(run_report(["--help"]).returncode, 0)

    def test_config_from_elsewhere_and_missing_records(self):
        with tempfile.TemporaryDirectory() as scratch:
            config = os.path.join(scratch, "robot.yaml")
            with open(config, "w") as f:
                f.write(CONFIG_YAML)
            run_dir = os.path.join(scratch, "run")
            os.mkdir(run_dir)
            result = run_report([run_dir, "--config", config])
            # Nothing recorded: README.md says what it could not show, and the status says so.
            self.assertEqual(result.returncode, 1, result.stderr)
            readme = read(os.path.join(run_dir, "README.md"))
            self.assertIn("- solve-time figure: no solves.csv rows", readme)


if __name__ == "__main__":
    unittest.main()

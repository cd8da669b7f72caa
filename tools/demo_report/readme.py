"""DIR/README.md: the report's index, in Markdown, linking the figures."""
import os

# The files a run may leave in DIR, and what each holds.
FILES = (("control.csv", "quadmpcd, one row per control tick (CLOCK_MONOTONIC s)"),
         ("solves.csv", "quadmpcd, one row per MPC solve"),
         ("ground_truth.csv", "quadmpc-sim, 500 Hz, simulated seconds"),
         ("sim_clock.csv", "quadmpc-sim, CLOCK_MONOTONIC of simulated time per pause"),
         ("phases.csv", "tools/demo, when each phase began and its command"),
         ("failures.txt", "tools/demo, what went wrong"),
         ("ctl.log", "quadmpc-ctl's messages"),
         ("quadmpcd.log", "the daemon's log"), ("sim.log", "the simulator's log"),
         ("config.yaml", "the robot's config the run used"),
         ("demo.mp4", "quadmpc-video, the session rendered after the run from ground_truth.csv"),
         ("demo.png", "the video's poster frame"))


def write_readme(run, numbers, figures, problems, not_drawn=""):
    """figures: [(file, caption)]; not_drawn: why the figures are not in DIR, if they are not
    (their captions are still listed, for the numbers in them)."""
    lines = (["# quadmpc demo report", ""] + failures(run) + session(run) + video(run) +
             ["## Numbers", ""] + (numbers or ["(no data)"]) + [""] +
             figure_list(figures, not_drawn))
    if problems:
        lines += ["## Not shown", ""] + [f"- {p}" for p in problems] + [""]
    lines += file_list(run)
    lines.append("Regenerate with `tools/demo-report DIR`.")
    with open(os.path.join(run.dir, "README.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


def failures(run):
    if not run.failures:
        return []
    return (["**This run failed**; what it recorded up to then is below.", ""] +
            [f"- {f}" for f in run.failures] + [""])


def session(run):
    if not run.phase_marks:
        return []
    lines = ["quadmpc-sim (MuJoCo, real time) and quadmpcd ran as separate processes over "
             "udp:// CAN buses and DDS. The session (phases.csv; t from the daemon's "
             "first control tick):", ""]
    for t, name, cmd in run.phase_marks:
        lines.append(f"- {t - run.t0:6.1f} s  **{name}**" + (f": `{cmd}`" if cmd else ""))
    return lines + [""]


def video(run):
    """The video tools/demo rendered after the session (quadmpc-video), when there is one."""
    if not os.path.exists(os.path.join(run.dir, "demo.mp4")):
        return []
    picture = ("[![the session: demo.mp4](demo.png)](demo.mp4)"
               if os.path.exists(os.path.join(run.dir, "demo.png")) else "[demo.mp4](demo.mp4)")
    return ["## Video", "", picture, "",
            "The session rendered offscreen after the run from the simulator's ground truth "
            "(30 fps, 1280×720; the caption from phases.csv and solves.csv), so the rendering "
            "could not disturb the real-time run.", ""]


def figure_list(figures, not_drawn):
    lines = ["## Figures", ""]
    if not_drawn and figures:
        lines += [f"Not drawn: {not_drawn}. What they would show:", ""]
    for i, (name, caption) in enumerate(figures, 1):
        lines += [f"{i}. **{name}**: {caption}", ""]
        if not not_drawn:
            lines += [f"   ![{name}]({name})", ""]
    return lines


def file_list(run):
    buses = tuple((f"{b}.log", "candump log of bus " + b + ", as the simulator saw it")
                  for b in run.config.get("buses", []))
    lines = ["## Files", ""]
    for name, what in FILES + buses:
        if os.path.exists(os.path.join(run.dir, name)):
            lines.append(f"- `{name}`: {what}")
    return lines + [""]

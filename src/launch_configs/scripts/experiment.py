#!/usr/bin/env python3
"""The paper's experiment (Section 6, Table 1) on the simulator, and the runner of its sweeps: blind versus
foothold-optimised walking over a terrain, over several terrain seeds, with ground-truth slips, edge
touchdowns, roll/pitch variance and falls from hexapod_sim/walk_metrics.h (recorded by the walk_experiment
node). The robot walks on its estimated state (the controller's estimator on TF and /odometry), in every
mode; each run also records the estimator's error against truth and the elevation map's error
(launch_configs/estimation_metrics.h). `--profile` selects the simulator's sensor model.

  experiment.py --seeds 10 --out build/experiment           # Table 1 (both modes, 10 seeds each)
  experiment.py --clock wall --jobs 1                       # the same in the wall-clock mode, one run at a time
  experiment.py --modes blind,optimised,optimised_lm,ablation --seeds 3
  experiment.py --print-commands --out DIR > runs.txt       # the run list, one shell command per run, e.g.
  parallel -j 4 < runs.txt                                  #   for GNU parallel or a Slurm array, then
  experiment.py --merge DIR [DIR ...] --out OUT             #   one results.json + report.md from them all
  experiment.py --demo --out build/demo                     # the README demo: one optimised run with
                                                            # rviz snapshots under Xvfb, one blind run

Each run is one `roslaunch launch_configs walk_experiment.launch` on its own ROS master port and in its own
process group, and writes `<out>/<label>.json` (label `<mode>_seed<k>`); `--jobs N` runs N of them at
once. A normal invocation runs the list and then merges it, exactly as `--merge` would. Modes:
  blind         planner and perception off, Eq. 3 footholds
  optimised     the foothold optimisation with the planner's default solver
  optimised_lm  the same with the bounded Levenberg-Marquardt solver (planner_solver:=lm)
  ablation      map heights and frozen targets, the optimisation switched off (max_adjustment:=0.001)
Clocks: `sim` (the default) is the deterministic lockstep mode, where perception and planning are events on
the simulated timeline; `wall` runs perception and the planner asynchronously on wall time (capped at real
time with perception on).
"""
import argparse
import fcntl
import json
import os
import re
import shlex
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
WS = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
SCRIPT = os.path.abspath(__file__)
# Each mode's walk_experiment.launch args.
MODES = {
    "blind": {"blind": "true"},
    "optimised": {"blind": "false"},
    "optimised_lm": {"blind": "false", "planner_solver": "lm"},
    "ablation": {"blind": "false", "max_adjustment": "0.001"},
}
CLOCKS = ("sim", "wall")
# The clock used when --clock is not given, if walk_experiment.launch has the `clock` arg (otherwise `wall`).
DEFAULT_CLOCK = "sim"
# Launch args that not every walk_experiment.launch declares (roslaunch rejects an undeclared arg), with the
# value that is the launch's behaviour without the arg ("": the planner's own setting). A mode's or the
# clock's value is passed when the launch declares the arg; when it does not, it is left out at that value
# and an error at any other.
OPTIONAL_LAUNCH_ARGS = {"clock": "wall", "planner_solver": "", "max_adjustment": "0"}
PROFILES = ("realistic", "ideal")
STRIDE = 0.09  # [m] one step of the tripod trot at 0.15 m/s: the tolerance of the distance walked
# estimator and map columns of a run's JSON (walk_experiment), summarised as medians over the runs
ESTIMATION_KEYS = ("estimator_pos_drift_m", "estimator_pos_drift_pct", "estimator_yaw_drift_deg",
                   "estimator_rp_rms_deg", "estimator_vel_rms", "estimator_z_err_m", "map_rmse_m", "map_edge_recall")
LABEL = re.compile(r"^(?:(?P<family>.+)_)?(?P<mode>optimised_lm|optimised|ablation|blind)_seed(?P<seed>\d+)$")


class LaunchArgError(RuntimeError):
    """A run needs a launch arg that walk_experiment.launch does not declare."""


def share_dir(pkg):
    return subprocess.check_output(["rospack", "find", pkg], text=True).strip()


def launch_file():
    return os.path.join(share_dir("launch_configs"), "launch", "walk_experiment.launch")


def declared_launch_args(path):
    """The names of the <arg>s a launch file declares."""
    return {a.get("name") for a in ET.parse(path).getroot().iter("arg")}


def resolve_optional_args(wanted, declared):
    """The optional launch args to pass: every one the launch declares; one it does not is left out at its
    legacy value and raises LaunchArgError at any other."""
    out = {}
    for name, value in wanted.items():
        if name in declared:
            out[name] = value
        elif str(value) != OPTIONAL_LAUNCH_ARGS[name]:
            raise LaunchArgError(f"walk_experiment.launch has no arg `{name}` (wanted {name}:={value}): this build "
                                 f"knows only {name}:={OPTIONAL_LAUNCH_ARGS[name]}")
    return out


def run_label(mode, seed, family=None):
    return f"{family}_{mode}_seed{seed}" if family else f"{mode}_seed{seed}"


def launch_args(mode, clock, declared):
    """walk_experiment.launch args of a mode and clock (without the per-run ones: terrain, output, ...)."""
    fixed = {k: v for k, v in MODES[mode].items() if k not in OPTIONAL_LAUNCH_ARGS}
    wanted = {"clock": clock}
    wanted.update({k: v for k, v in MODES[mode].items() if k in OPTIONAL_LAUNCH_ARGS})
    fixed.update(resolve_optional_args(wanted, declared))
    return fixed


# --- one run -------------------------------------------------------------------------------------------------

def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def reserve_port():
    """A free port for a ROS master that no other run on this machine was given in the last two minutes
    (runs started at once could otherwise pick the same one before either master binds it)."""
    registry = os.path.join(tempfile.gettempdir(), "hexapod_experiment_ports")
    with open(registry, "a+") as f:
        fcntl.flock(f, fcntl.LOCK_EX)
        f.seek(0)
        now = time.time()
        recent = {}
        for line in f.read().split("\n"):
            parts = line.split()
            if len(parts) == 2 and now - float(parts[1]) < 120.0:
                recent[int(parts[0])] = float(parts[1])
        for _ in range(100):
            port = free_port()
            if port not in recent:
                break
        recent[port] = now
        f.seek(0)
        f.truncate()
        f.write("".join(f"{p} {t}\n" for p, t in recent.items()))
    return port


def seeded_terrain(base_path, seed, out_dir):
    """Copy of a terrain file with every generator's seed replaced by `seed` (written atomically: runs of
    the same seed may write it at once)."""
    with open(base_path) as f:
        doc = yaml.safe_load(f)

    def reseed(node):
        if isinstance(node, dict):
            for k, v in node.items():
                if k == "seed":
                    node[k] = int(seed)
                else:
                    reseed(v)
        elif isinstance(node, list):
            for v in node:
                reseed(v)

    reseed(doc)
    name = os.path.splitext(os.path.basename(base_path))[0]
    path = os.path.join(out_dir, f"{name}_seed{seed}.yaml")
    fd, tmp = tempfile.mkstemp(dir=out_dir, prefix=f".{name}_seed{seed}.", suffix=".yaml")
    with os.fdopen(fd, "w") as f:
        yaml.safe_dump(doc, f, sort_keys=False)
    os.replace(tmp, path)
    return path


class Xvfb:
    def __init__(self):
        self.display = 99
        while os.path.exists(f"/tmp/.X11-unix/X{self.display}") or os.path.exists(f"/tmp/.X{self.display}-lock"):
            self.display += 1
        self.proc = subprocess.Popen(["Xvfb", f":{self.display}", "-screen", "0", "1280x960x24", "-nolisten", "tcp"],
                                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        for _ in range(50):
            if os.path.exists(f"/tmp/.X11-unix/X{self.display}"):
                break
            time.sleep(0.1)

    def shot(self, path):
        subprocess.run(["import", "-display", f":{self.display}", "-window", "root", path], check=False)

    def close(self):
        self.proc.terminate()
        self.proc.wait()


def settings_of(args):
    """The settings a run records in its JSON (`runner`), and that the report's header reads back."""
    return {"terrain": args.terrain, "family": args.family, "speed": args.speed, "distance": args.distance,
            "sim_timeout": args.sim_timeout, "wall_timeout": args.wall_timeout, "profile": args.profile,
            "clock": args.clock, "max_rtf": args.max_rtf}


def run_once(mode, seed, out_dir, args, declared, snapshots=None):
    """One run: its roslaunch on a master port of its own, in a process group of its own (ended on any exit
    of this function); writes `<out>/<label>.json`: the node's metrics plus `mode`, `seed`, the runner's
    `settings`, and in the `wall` object (what differs between two runs of the same settings) the run's
    `runner_time` [s], `host` and `command` (a stub with `result` = "no result" when the node wrote
    nothing). With `snapshots` (rviz under Xvfb) the run uses the ROS stack (clock:=wall)."""
    label = run_label(mode, seed, args.family)
    result = os.path.join(out_dir, f"{label}.json")
    log = os.path.join(out_dir, f"{label}.log")
    if os.path.exists(result):
        os.remove(result)
    terrains = os.path.join(out_dir, "terrains")
    os.makedirs(terrains, exist_ok=True)
    terrain = seeded_terrain(args.terrain, seed, terrains)
    port = reserve_port()
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{port}", ROS_HOSTNAME="127.0.0.1")
    xvfb = None
    largs = [f"terrain:={terrain}", f"output:={result}", f"label:={label}", f"speed:={args.speed}",
             f"distance:={args.distance}", f"timeout:={args.sim_timeout}", f"sensor_profile:={args.profile}"]
    largs += [f"{k}:={v}" for k, v in launch_args(mode, "wall" if snapshots else args.clock, declared).items()]
    if args.max_rtf is not None:
        largs.append(f"max_real_time_factor:={args.max_rtf}")
    if snapshots:
        xvfb = Xvfb()
        env.update(DISPLAY=f":{xvfb.display}", LIBGL_ALWAYS_SOFTWARE="1")
        largs.append("rviz:=true")
    cmd = ["roslaunch", "-p", str(port), "launch_configs", "walk_experiment.launch"] + largs
    print(f"[experiment] {label}: {' '.join(cmd)}", flush=True)
    t0 = time.time()
    outcome = "no result"
    with open(log, "w") as logf:
        proc = subprocess.Popen(cmd, env=env, stdout=logf, stderr=subprocess.STDOUT, start_new_session=True)
        taken = []
        next_shot = 8.0  # rviz needs a few seconds to come up
        try:
            while proc.poll() is None:
                if time.time() - t0 > args.wall_timeout:
                    print(f"[experiment] {label}: wall-clock timeout after {args.wall_timeout} s", flush=True)
                    outcome = "wall timeout"
                    break
                if snapshots and time.time() - t0 >= next_shot:
                    path = os.path.join(out_dir, f"{label}_frame{len(taken):03d}.png")
                    xvfb.shot(path)
                    taken.append(path)
                    next_shot += 2.0
                time.sleep(0.1)
        finally:
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGINT)
                try:
                    proc.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    os.killpg(proc.pid, signal.SIGKILL)
                    proc.wait()
            if xvfb:
                xvfb.close()
    if snapshots and taken:
        # keep `snapshots` frames evenly spread over the run (the last one may show the shutdown)
        usable = [p for p in taken[:-1] if os.path.getsize(p) > 0] or taken
        keep = [usable[round(i * (len(usable) - 1) / max(1, snapshots - 1))] for i in range(min(snapshots, len(usable)))]
        for i, src in enumerate(keep):
            shutil.copy(src, os.path.join(out_dir, f"walk_{i}.png"))
        for p in taken:
            os.remove(p)
    wall = time.time() - t0
    r = None
    if os.path.exists(result):
        try:
            with open(result) as f:
                r = json.load(f)
        except ValueError:
            r = None
    if r is None:
        print(f"[experiment] {label}: no result (see {log})", flush=True)
        r = {"label": label, "result": outcome, "log": log}
    r.update(label=label, mode=mode, seed=seed, settings=settings_of(args))
    if snapshots:
        r["settings"]["clock"] = "wall"
    w = r.get("wall") if isinstance(r.get("wall"), dict) else {}
    w.update(runner_time=wall, host=socket.gethostname(), command=" ".join(shlex.quote(c) for c in cmd))
    r["wall"] = w
    r.setdefault("sensor_profile", args.profile)
    write_json(result, r)
    if "slips" in r:
        print(f"[experiment] {label}: {r['result']}, {r['slips']} slips, {r['edge_touchdowns']}/{r['touchdowns']} "
              f"edge touchdowns, {r['distance']:.3f} m, roll var {r['roll_variance']:.2e}, "
              f"pitch var {r['pitch_variance']:.2e}, estimator drift {fmt(r.get('estimator_pos_drift_m'), '.3f')} m "
              f"yaw {fmt(r.get('estimator_yaw_drift_deg'), '.2f')} deg, map RMSE {fmt(r.get('map_rmse_m'), '.4f')} m "
              f"({wall:.0f} s wall)", flush=True)
    return r


def write_json(path, obj):
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(path), prefix=".", suffix=".json")
    with os.fdopen(fd, "w") as f:
        json.dump(obj, f, indent=2)
        f.write("\n")
    os.replace(tmp, path)


# --- the run list --------------------------------------------------------------------------------------------

def suite_paper(args):
    """The paper's experiment: the strips course (or --terrain), seeds 1..10 by default."""
    terrain = args.terrain or os.path.join(share_dir("hexapod_sim"), "config", "terrains", "strips.yaml")
    return [(None, terrain)]


def families(names):
    """(family, file) pairs from hexapod_sim/config/terrains/families (docs/terrain_format.md)."""
    def suite(args):
        d = os.path.join(share_dir("hexapod_sim"), "config", "terrains")
        return [(n, os.path.join(d, "strips.yaml") if n == "strips" else os.path.join(d, "families", n + ".yaml"))
                for n in names]
    return suite


# --suite: name -> the (family, terrain file) pairs it runs; every pair runs every mode and seed
SUITES = {
    "paper": suite_paper,
    # the terrain families at a moderate setting, and at the hard end of each family's parameter
    "families": families(["strips", "strips_tall_0.12", "stairs_0.08", "stones_0.08", "blocks_0.06", "slope_10",
                          "course"]),
    "full": families(["strips", "strips_tall_0.15", "stairs_0.12", "stones_0.12", "blocks_0.10", "slope_15",
                      "course_hard"]),
}


def run_list(args):
    """[(mode, seed, family, terrain)] of an invocation, seed-major (a seed's modes run side by side)."""
    runs = []
    for family, terrain in SUITES[args.suite](args):
        for seed in range(args.first_seed, args.first_seed + args.seeds):
            for mode in args.modes:
                runs.append((mode, seed, family, os.path.abspath(terrain)))
    return runs


def one_command(run, args):
    """The self-contained shell command of one run (it sources the workspace and writes the run's JSON)."""
    mode, seed, family, terrain = run
    argv = ["/usr/bin/python3", SCRIPT, "--one", f"{mode}:{seed}", "--out", args.out, "--terrain", terrain,
            "--clock", args.clock, "--profile", args.profile, "--speed", repr(args.speed),
            "--distance", repr(args.distance), "--sim-timeout", repr(args.sim_timeout),
            "--wall-timeout", repr(args.wall_timeout)]
    if family:
        argv += ["--family", family]
    if args.max_rtf is not None:
        argv += ["--max-rtf", repr(args.max_rtf)]
    script = (f"source {shlex.quote(os.path.join(HERE, 'env.sh'))} && ws_source_install && exec "
              + " ".join(shlex.quote(a) for a in argv))
    return "bash -c " + shlex.quote(script)


def hms(seconds):
    seconds = int(round(seconds))
    return f"{seconds // 3600}:{seconds // 60 % 60:02d}:{seconds % 60:02d}" if seconds >= 3600 else \
        f"{seconds // 60}:{seconds % 60:02d}"


def execute(runs, args):
    """Runs the run list's commands, `args.jobs` at a time, each in a process group of its own; a progress
    line per finished run with an ETA. Returns the paths of the runs' JSONs."""
    pending = [(run, one_command(run, args)) for run in runs]
    total, done, t0 = len(pending), 0, time.time()
    running = {}  # Popen -> run
    paths = []

    def stop_all(signum=None, frame=None):
        for p in running:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        for p in running:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
        if signum is not None:
            sys.exit(128 + signum)

    old = signal.signal(signal.SIGTERM, stop_all)
    try:
        while pending or running:
            while pending and len(running) < args.jobs:
                run, cmd = pending.pop(0)
                running[subprocess.Popen(["bash", "-c", cmd], start_new_session=True)] = run
            time.sleep(0.2)
            for p in [p for p in running if p.poll() is not None]:
                mode, seed, family, _ = running.pop(p)
                done += 1
                label = run_label(mode, seed, family)
                path = os.path.join(args.out, f"{label}.json")
                paths.append(path)
                try:
                    with open(path) as f:
                        r = json.load(f)
                except (OSError, ValueError):
                    r = {"result": f"no JSON (exit {p.returncode})"}
                elapsed = time.time() - t0
                eta = elapsed / done * (total - done)
                run_s = (r.get("wall") or {}).get("runner_time", 0.0) if isinstance(r.get("wall"), dict) else 0.0
                what = (f"{r['result']}, {r['slips']} slips, {r['distance']:.3f} m, {run_s:.0f} s"
                        if "slips" in r else r["result"])
                print(f"[experiment] {done}/{total} {label}: {what} | elapsed {hms(elapsed)}, "
                      f"ETA {hms(eta)} ({args.jobs} at once)", flush=True)
    except KeyboardInterrupt:
        stop_all()
        raise
    finally:
        signal.signal(signal.SIGTERM, old)
    return paths


# --- merge and report ----------------------------------------------------------------------------------------

def fmt(v, spec):
    """v formatted with spec, or 'n/a' when missing (null in the JSON: no estimate or no map)."""
    return "n/a" if v is None else format(v, spec)


def median(values):
    vs = sorted(v for v in values if v is not None)
    if not vs:
        return None
    m = len(vs) // 2
    return vs[m] if len(vs) % 2 else 0.5 * (vs[m - 1] + vs[m])


def load_run(path):
    """A run's JSON with `mode`, `seed` (and `family`) filled in from its label where the file lacks them;
    None for a file that is not a run's JSON."""
    try:
        with open(path) as f:
            r = json.load(f)
    except (OSError, ValueError):
        return None
    if not isinstance(r, dict) or "label" not in r or "result" not in r:
        return None
    m = LABEL.match(r["label"])
    if "mode" not in r or "seed" not in r:
        if not m:
            return None
        r.setdefault("mode", m.group("mode"))
        r.setdefault("seed", int(m.group("seed")))
    if m and m.group("family") and "family" not in r:
        r["family"] = m.group("family")
    r.setdefault("family", (r.get("settings") or {}).get("family"))
    wall = r.get("wall") if isinstance(r.get("wall"), dict) else {}
    r.setdefault("wall_time", wall.get("runner_time", 0.0))  # for the summary and report
    if wall.get("host"):
        r.setdefault("host", wall["host"])
    r["source"] = os.path.abspath(path)
    return r


def collect(paths_or_dirs):
    """Every run JSON of the given files and directories (not recursive); a label twice is an error unless
    both files hold the same run, or one of them has no result."""
    files = []
    for p in paths_or_dirs:
        if os.path.isdir(p):
            files += [os.path.join(p, f) for f in sorted(os.listdir(p))
                      if f.endswith(".json") and f != "results.json" and not f.startswith(".")]
        else:
            files.append(p)
    runs = {}
    for f in files:
        r = load_run(f)
        if r is None:
            continue
        old = runs.get(r["label"])
        if old is not None:
            strip = lambda x: {k: v for k, v in x.items() if k != "source"}  # noqa: E731
            if strip(old) == strip(r) or "slips" not in r:
                continue
            if "slips" in old:
                raise ValueError(f"run {r['label']} twice, with different results: {old['source']} and {r['source']}")
        runs[r["label"]] = r
    order = {m: i for i, m in enumerate(MODES)}
    return sorted(runs.values(), key=lambda r: (r.get("family") or "", r["seed"], order.get(r["mode"], 99)))


def summarise(runs):
    rows = {}
    for mode in MODES:
        rs = [r for r in runs if r["mode"] == mode]
        ok = [r for r in rs if "slips" in r]
        if not rs:
            continue
        n = max(1, len(ok))
        rows[mode] = {
            "runs": len(rs),
            "completed": sum(1 for r in ok if r["result"] == "completed"),
            "falls": sum(1 for r in ok if r["fell"]),
            "no_result": len(rs) - len(ok),
            "slips": sum(r["slips"] for r in ok),
            "touchdowns": sum(r["touchdowns"] for r in ok),
            "edge_touchdowns": sum(r["edge_touchdowns"] for r in ok),
            "roll_variance": sum(r["roll_variance"] for r in ok) / n,
            "pitch_variance": sum(r["pitch_variance"] for r in ok) / n,
            "mean_speed": sum(r["mean_speed"] for r in ok) / n,
            "distance_min": min((r["distance"] for r in ok), default=None),
            "distance_max": max((r["distance"] for r in ok), default=None),
            "contact_msgs_dropped": sum(r.get("contact_msgs_dropped") or 0 for r in ok),
            "wall_time": sum(r.get("wall_time") or 0.0 for r in rs),
            "sensor_profile": ",".join(sorted({r.get("sensor_profile", "unknown") for r in ok})) or None,
        }
        for key in ESTIMATION_KEYS:  # medians over the runs (seeds)
            rows[mode][key + "_median"] = median(r.get(key) for r in ok)
        rows[mode]["estimator_pos_drift_m_max"] = max(
            (r["estimator_pos_drift_m"] for r in ok if r.get("estimator_pos_drift_m") is not None), default=None)
    if "blind" in rows:
        b = rows["blind"]
        for mode, o in rows.items():
            if mode == "blind":
                continue
            # the paper's Table 1: optimised / blind = 2 / 47 slips, 2.72 / 5.71 roll and 3.21 / 5.40 pitch variance
            o["slip_reduction_pct"] = 100.0 * (1 - o["slips"] / b["slips"]) if b["slips"] else None
            o["roll_variance_ratio_pct"] = 100.0 * o["roll_variance"] / b["roll_variance"] if b["roll_variance"] else None
            o["pitch_variance_ratio_pct"] = (100.0 * o["pitch_variance"] / b["pitch_variance"]
                                             if b["pitch_variance"] else None)
    return rows


def span(values):
    vs = sorted({v for v in values if v is not None}, key=str)
    return ", ".join(str(v) for v in vs) if vs else "?"


def write_report(path, rows, runs, extra="", elapsed=None):
    settings = [r.get("settings") or {} for r in runs]
    seeds = sorted({r["seed"] for r in runs})
    terrains = span(os.path.basename(s["terrain"]) if s.get("terrain") else None for s in settings)
    lines = ["# Experiment report: blind vs foothold-optimised walking (paper Table 1)", "",
             f"Terrain: `{terrains}`, seeds {span(seeds) if len(seeds) < 3 else f'{seeds[0]}..{seeds[-1]}'}, "
             f"speed {span(s.get('speed') for s in settings)} m/s, distance {span(s.get('distance') for s in settings)} m, "
             f"sensor profile `{span(r.get('sensor_profile') for r in runs)}`, clock "
             f"`{span(s.get('clock') for s in settings)}`; the robot walks on its state estimate in every mode. Metrics: "
             "hexapod_sim/walk_metrics.h, estimator and map errors: launch_configs/estimation_metrics.h "
             "(docs/experiment.md).", "",
             "| mode | runs | completed | falls | slips | edge touchdowns | roll var (1e-4 rad²) | pitch var (1e-4 rad²) "
             "| mean speed (m/s) | est. drift (% of distance) | est. yaw drift (°) | map RMSE (cm) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for mode, r in rows.items():
        map_cm = r["map_rmse_m_median"]
        lines.append(f"| {mode} | {r['runs']} | {r['completed']} | {r['falls']} | {r['slips']} | "
                     f"{r['edge_touchdowns']}/{r['touchdowns']} | {r['roll_variance'] * 1e4:.2f} | "
                     f"{r['pitch_variance'] * 1e4:.2f} | {r['mean_speed']:.3f} | "
                     f"{fmt(r['estimator_pos_drift_pct_median'], '.2f')} | {fmt(r['estimator_yaw_drift_deg_median'], '.2f')} | "
                     f"{fmt(None if map_cm is None else map_cm * 100, '.2f')} |")
    lines += ["", "Estimator and map columns: medians over the runs. Paper (10 runs each, real robot): blind 47 slips, "
              "roll 5.71, pitch 5.40; optimised 2 slips, roll 2.72, pitch 3.21 (1e-4 rad²)."]
    for mode, o in rows.items():
        if mode != "blind" and o.get("roll_variance_ratio_pct") is not None:
            paper = " (paper 96 %, 48 %, 59 %)" if mode == "optimised" else ""
            lines += ["", f"{mode} / blind: slips {fmt(o.get('slip_reduction_pct'), '.0f')} % fewer, "
                      f"roll variance {o['roll_variance_ratio_pct']:.0f} %, "
                      f"pitch variance {fmt(o.get('pitch_variance_ratio_pct'), '.0f')} %{paper}."]
    if "blind" in rows and "optimised" in rows:
        b, o = rows["blind"], rows["optimised"]
        red = o.get("slip_reduction_pct")
        falls = sum(r["falls"] for r in rows.values())
        crossed = all(r["completed"] == r["runs"] for r in rows.values())
        yes = lambda ok: "met" if ok else "NOT met"  # noqa: E731
        lines += ["", f"Goals: optimised slips >= 90 % fewer than blind: {yes(red is not None and red >= 90)} "
                  f"({o['slips']} vs {b['slips']}); no falls: {yes(falls == 0)} ({falls}); every run crossed: "
                  f"{yes(crossed)}."]
    done = [r for r in runs if "slips" in r and r["result"] == "completed" and (r.get("settings") or {}).get("distance")]
    if done:
        off = [abs(r["distance"] - r["settings"]["distance"]) for r in done]
        lines += ["", f"Distance walked against the request: {min(r['distance'] for r in done):.4f}–"
                  f"{max(r['distance'] for r in done):.4f} m over {len(done)} completed runs, at most "
                  f"{max(off) * 1000:.1f} mm off (one stride: {STRIDE * 100:.0f} cm); contact messages lost: "
                  f"{sum(r.get('contact_msgs_dropped') or 0 for r in done)}."]
    hosts = sorted({r.get("host") for r in runs if r.get("host")})
    lines += ["", f"Wall time: {hms(sum(r.get('wall_time') or 0 for r in runs))} of runs added up"
              + (f", on {', '.join(hosts)}" if hosts else "")
              + (f"; this invocation {hms(elapsed['wall_time'])} with {elapsed['jobs']} at once" if elapsed else "")
              + "."]
    lines += ["", "## Runs", "",
              "| run | result | slips | edge touchdowns | distance (m) | roll var | pitch var | est. drift (m) "
              "| est. yaw drift (°) | est. roll/pitch RMS (°) | est. velocity RMS (m/s) | map RMSE (cm) | wall (s) |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in runs:
        if "slips" in r:
            m = r.get("map_rmse_m")
            lines.append(f"| {r['label']} | {r['result']} | {r['slips']} | {r['edge_touchdowns']}/{r['touchdowns']} | "
                         f"{r['distance']:.3f} | {r['roll_variance']:.2e} | {r['pitch_variance']:.2e} | "
                         f"{fmt(r.get('estimator_pos_drift_m'), '.3f')} | {fmt(r.get('estimator_yaw_drift_deg'), '.2f')} | "
                         f"{fmt(r.get('estimator_rp_rms_deg'), '.2f')} | {fmt(r.get('estimator_vel_rms'), '.3f')} | "
                         f"{fmt(None if m is None else m * 100, '.2f')} | {r['wall_time']:.0f} |")
        else:
            lines.append(f"| {r['label']} | {r['result']} (log: {r.get('log', '?')}) | | | | | | | | | | | "
                         f"{r['wall_time']:.0f} |")
    if extra:
        lines += ["", extra]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def merge(sources, out, extra="", elapsed=None):
    """results.json (`summary` per mode, every run; `families` per family when there are several) and
    report.md in `out` from the run JSONs of `sources` (files or directories). Returns the runs."""
    runs = collect(sources)
    os.makedirs(out, exist_ok=True)
    rows = summarise(runs)
    doc = {"sensor_profile": span(r.get("sensor_profile") for r in runs),
           "clock": span((r.get("settings") or {}).get("clock") for r in runs),
           "summary": rows, "runs": runs}
    if elapsed:
        doc["elapsed"] = elapsed  # the invocation that ran the runs: wall time, jobs
    families = sorted({r.get("family") for r in runs if r.get("family")})
    if families:
        doc["families"] = {f: summarise([r for r in runs if r.get("family") == f]) for f in families}
    write_json(os.path.join(out, "results.json"), doc)
    write_report(os.path.join(out, "report.md"), rows, runs, extra, elapsed)
    print(f"[experiment] {len(runs)} runs merged: {os.path.join(out, 'results.json')}, "
          f"{os.path.join(out, 'report.md')}", flush=True)
    return runs


# --- command line --------------------------------------------------------------------------------------------

def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", default=os.path.join(WS, "build", "experiment"))
    p.add_argument("--suite", choices=sorted(SUITES), default="paper",
                   help="the run list: paper (default) = the strips course (or --terrain), seeds 1..10")
    p.add_argument("--terrain", default=None, help="terrain file (default: hexapod_sim strips.yaml); every `seed:` "
                   "key is replaced by the run's seed")
    p.add_argument("--family", default=None, help=argparse.SUPPRESS)  # a suite's terrain family (label prefix)
    p.add_argument("--seeds", type=int, default=10)
    p.add_argument("--first-seed", type=int, default=1)
    p.add_argument("--modes", default="blind,optimised", help=f"comma-separated, of {', '.join(MODES)}")
    p.add_argument("--clock", choices=CLOCKS, default=None,
                   help=f"sim: the deterministic lockstep mode (default when the launch file has it); wall: "
                        f"perception and planning asynchronous on wall time")
    p.add_argument("--jobs", type=int, default=max(1, (os.cpu_count() or 2) - 1),
                   help="runs at once, each on its own ROS master (default: cores minus one, at least 1)")
    p.add_argument("--print-commands", action="store_true",
                   help="print the run list, one self-contained shell command per run, and exit")
    p.add_argument("--merge", nargs="+", metavar="DIR", default=None,
                   help="merge the run JSONs of these directories (or files) into --out/results.json and report.md")
    p.add_argument("--one", metavar="MODE:SEED", default=None, help="run one run and write its JSON (no merge)")
    p.add_argument("--profile", choices=PROFILES, default="realistic",
                   help="the simulator's sensor and actuator model (bullet_sim sensors/profile): realistic "
                        "(default) or ideal (exact sensors and actuators)")
    p.add_argument("--speed", type=float, default=0.15)
    p.add_argument("--distance", type=float, default=None,
                   help="walking distance [m] (default 4.5: the whole strips course; 2.4 with --demo)")
    p.add_argument("--sim-timeout", type=float, default=60.0, help="sim seconds allowed for the walk")
    p.add_argument("--wall-timeout", type=float, default=600.0, help="wall seconds allowed for one run")
    p.add_argument("--max-rtf", type=float, default=None,
                   help="cap on the lockstep real-time factor (default: the launch file's; 0: no cap)")
    p.add_argument("--demo", action="store_true", help="one optimised run with rviz snapshots, one blind run")
    args = p.parse_args(argv)
    args.modes = [m.strip() for m in args.modes.split(",") if m.strip()]
    unknown = [m for m in args.modes if m not in MODES]
    if unknown:
        p.error(f"--modes: unknown {', '.join(unknown)} (choose from {', '.join(MODES)})")
    if args.jobs < 1:
        p.error("--jobs must be at least 1")
    if args.distance is None:
        args.distance = 2.4 if args.demo else 4.5
    args.out = os.path.abspath(args.out)  # nodes run with ~/.ros as their working directory
    if args.terrain:
        args.terrain = os.path.abspath(args.terrain)
    return args


def choose_clock(args, declared):
    """--clock, or the default: DEFAULT_CLOCK when the launch file has the `clock` arg, else wall."""
    if args.clock is None:
        args.clock = DEFAULT_CLOCK if "clock" in declared else "wall"
        if args.clock != DEFAULT_CLOCK:
            print(f"[experiment] walk_experiment.launch has no `clock` arg: the wall-clock mode", file=sys.stderr)
    for mode in args.modes:  # fails early, before any run, on an arg the launch file lacks
        launch_args(mode, args.clock, declared)


def main(argv=None):
    args = parse_args(argv)
    if args.merge:
        merge(args.merge, args.out)
        return 0
    try:
        declared = declared_launch_args(launch_file())
        choose_clock(args, declared)
    except LaunchArgError as e:
        print(f"[experiment] {e}", file=sys.stderr)
        return 2
    os.makedirs(args.out, exist_ok=True)

    if args.one:
        signal.signal(signal.SIGTERM, lambda signum, frame: sys.exit(128 + signum))  # ends the run's group
        mode, _, seed = args.one.partition(":")
        if mode not in MODES or not seed.isdigit():
            print(f"[experiment] --one {args.one}: want MODE:SEED", file=sys.stderr)
            return 2
        if args.terrain is None:
            args.terrain = suite_paper(args)[0][1]
        r = run_once(mode, int(seed), args.out, args, declared)
        return 0 if "slips" in r else 1

    if args.demo:
        args.seeds = 1
        args.clock = "wall"  # both runs on the ROS stack: the snapshot run needs it, and one clock compares fairly
        args.terrain = args.terrain or suite_paper(args)[0][1]
        paths = []
        for mode, snapshots in (("optimised", 4), ("blind", None)):
            run_once(mode, args.first_seed, args.out, args, declared, snapshots=snapshots)
            paths.append(os.path.join(args.out, run_label(mode, args.first_seed) + ".json"))
        images = [os.path.join(args.out, f"walk_{i}.png") for i in range(4)]
        images = [i for i in images if os.path.exists(i)]
        extra = "## Snapshots\n\n" + "\n".join(f"![{os.path.basename(i)}]({os.path.basename(i)})" for i in images)
        if os.path.exists(os.path.join(args.out, "robot.png")):
            extra += "\n![robot model](robot.png)"
        runs = merge(paths, args.out, extra)
        return 0 if all("slips" in r for r in runs) else 1

    runs = run_list(args)
    if args.print_commands:
        for run in runs:
            print(one_command(run, args))
        return 0
    if args.clock == "wall" and args.jobs > 1 and any(m != "blind" for m in args.modes):
        # measured: 10 seeds, 2 jobs on 2 cores: optimised 14 slips against 4 one at a time
        print("[experiment] note: in the wall-clock mode, perception and the planner of runs side by side share the "
              "cores and answer later in sim time: the perceptive results depend on --jobs", file=sys.stderr)
    print(f"[experiment] {len(runs)} runs, {args.jobs} at once, clock {args.clock}, out {args.out}", flush=True)
    t0 = time.time()
    paths = execute(runs, args)
    merged = merge(paths, args.out, elapsed={"wall_time": time.time() - t0, "jobs": args.jobs})
    print(f"[experiment] report: {os.path.join(args.out, 'report.md')}")
    return 0 if len(merged) == len(runs) and all("slips" in r for r in merged) else 1


if __name__ == "__main__":
    sys.exit(main())

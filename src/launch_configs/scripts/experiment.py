#!/usr/bin/env python3
"""The paper's experiment (Section 6, Table 1) on the simulator: blind versus foothold-optimised walking
over the irregular strips course, over several terrain seeds, with ground-truth slips, edge touchdowns,
roll/pitch variance and falls from hexapod_sim/walk_metrics.h (recorded by the walk_experiment node).
The robot walks on its estimated state (the controller's estimator on TF and /odometry), both modes; each
run also records the estimator's error against truth and the elevation map's error
(launch_configs/estimation_metrics.h). `--profile` selects the simulator's sensor model.

  experiment.py --seeds 10 --out build/experiment           # Table 1 (both modes, 10 seeds each)
  experiment.py --profile ideal --out build/experiment_ideal   # the same with exact sensors and actuators
  experiment.py --demo --out build/demo                     # the README demo: one optimised run with
                                                            # rviz snapshots under Xvfb, one blind run

Each run is one `roslaunch launch_configs walk_experiment.launch` on its own ROS master port; the stack
runs in lockstep on sim time, so results do not depend on the machine's load.
"""
import argparse
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
WS = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
MODES = {"blind": {"blind": "true"}, "optimised": {"blind": "false"}}
PROFILES = ("realistic", "ideal")
# estimator and map columns of a run's JSON (walk_experiment), summarised as medians over the runs
ESTIMATION_KEYS = ("estimator_pos_drift_m", "estimator_pos_drift_pct", "estimator_yaw_drift_deg",
                   "estimator_rp_rms_deg", "estimator_vel_rms", "estimator_z_err_m", "map_rmse_m", "map_edge_recall")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def share_dir(pkg):
    return subprocess.check_output(["rospack", "find", pkg], text=True).strip()


def seeded_terrain(base_path, seed, out_dir):
    """Copy of a terrain file with every generator's seed replaced by `seed`."""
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
    with open(path, "w") as f:
        yaml.safe_dump(doc, f, sort_keys=False)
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


def run_once(mode, terrain, seed, out_dir, args, snapshots=None):
    label = f"{mode}_seed{seed}"
    result = os.path.join(out_dir, f"{label}.json")
    log = os.path.join(out_dir, f"{label}.log")
    if os.path.exists(result):
        os.remove(result)
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{port}", ROS_HOSTNAME="127.0.0.1")
    xvfb = None
    launch_args = [f"terrain:={terrain}", f"output:={result}", f"label:={label}", f"speed:={args.speed}",
                   f"distance:={args.distance}", f"timeout:={args.sim_timeout}",
                   f"sensor_profile:={args.profile}"]
    launch_args += [f"{k}:={v}" for k, v in MODES[mode].items()]
    if args.max_rtf is not None:
        launch_args.append(f"max_real_time_factor:={args.max_rtf}")
    # the deterministic lockstep mode (clock:=sim) by default; the demo's rviz needs the ROS stack (clock:=wall)
    launch_args.append("clock:=wall" if snapshots else "clock:=sim")
    if snapshots:
        xvfb = Xvfb()
        env.update(DISPLAY=f":{xvfb.display}", LIBGL_ALWAYS_SOFTWARE="1")
        launch_args.append("rviz:=true")
    cmd = ["roslaunch", "-p", str(port), "launch_configs", "walk_experiment.launch"] + launch_args
    print(f"[experiment] {label}: {' '.join(cmd)}", flush=True)
    t0 = time.time()
    with open(log, "w") as logf:
        proc = subprocess.Popen(cmd, env=env, stdout=logf, stderr=subprocess.STDOUT, start_new_session=True)
        taken = []
        next_shot = 8.0  # rviz needs a few seconds to come up
        try:
            while proc.poll() is None:
                if time.time() - t0 > args.wall_timeout:
                    print(f"[experiment] {label}: wall-clock timeout after {args.wall_timeout} s", flush=True)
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
    if not os.path.exists(result):
        print(f"[experiment] {label}: no result (see {log})", flush=True)
        return {"label": label, "mode": mode, "seed": seed, "result": "no result", "log": log, "wall_time": wall}
    with open(result) as f:
        r = json.load(f)
    r.update(mode=mode, seed=seed, wall_time=wall)
    r.setdefault("sensor_profile", args.profile)
    print(f"[experiment] {label}: {r['result']}, {r['slips']} slips, {r['edge_touchdowns']}/{r['touchdowns']} "
          f"edge touchdowns, {r['distance']:.2f} m, roll var {r['roll_variance']:.2e}, "
          f"pitch var {r['pitch_variance']:.2e}, estimator drift {fmt(r.get('estimator_pos_drift_m'), '.3f')} m "
          f"yaw {fmt(r.get('estimator_yaw_drift_deg'), '.2f')} deg, map RMSE {fmt(r.get('map_rmse_m'), '.4f')} m "
          f"({wall:.0f} s wall)", flush=True)
    return r


def fmt(v, spec):
    """v formatted with spec, or 'n/a' when missing (null in the JSON: no estimate or no map)."""
    return "n/a" if v is None else format(v, spec)


def median(values):
    vs = sorted(v for v in values if v is not None)
    if not vs:
        return None
    m = len(vs) // 2
    return vs[m] if len(vs) % 2 else 0.5 * (vs[m - 1] + vs[m])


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
            "sensor_profile": ",".join(sorted({r.get("sensor_profile", "unknown") for r in ok})) or None,
        }
        for key in ESTIMATION_KEYS:  # medians over the runs (seeds)
            rows[mode][key + "_median"] = median(r.get(key) for r in ok)
        rows[mode]["estimator_pos_drift_m_max"] = max(
            (r["estimator_pos_drift_m"] for r in ok if r.get("estimator_pos_drift_m") is not None), default=None)
    if "blind" in rows and "optimised" in rows:
        b, o = rows["blind"], rows["optimised"]
        # the paper's Table 1: optimised / blind = 2 / 47 slips, 2.72 / 5.71 roll and 3.21 / 5.40 pitch variance
        rows["optimised"]["slip_reduction_pct"] = 100.0 * (1 - o["slips"] / b["slips"]) if b["slips"] else None
        rows["optimised"]["roll_variance_ratio_pct"] = (100.0 * o["roll_variance"] / b["roll_variance"]
                                                         if b["roll_variance"] else None)
        rows["optimised"]["pitch_variance_ratio_pct"] = (100.0 * o["pitch_variance"] / b["pitch_variance"]
                                                          if b["pitch_variance"] else None)
    return rows


def write_report(path, rows, runs, args, extra=""):
    lines = ["# Experiment report: blind vs foothold-optimised walking (paper Table 1)", "",
             f"Terrain: `{args.terrain}`, seeds {args.first_seed}..{args.first_seed + args.seeds - 1}, "
             f"speed {args.speed} m/s, distance {args.distance} m, sensor profile `{args.profile}`; the robot "
             "walks on its state estimate in both modes. Metrics: hexapod_sim/walk_metrics.h, estimator and map "
             "errors: launch_configs/estimation_metrics.h (docs/experiment.md).", "",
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
    o = rows.get("optimised", {})
    if o.get("roll_variance_ratio_pct") is not None:
        lines += ["", f"Optimised / blind: slips {fmt(o.get('slip_reduction_pct'), '.0f')} % fewer (paper 96 %), "
                  f"roll variance {o['roll_variance_ratio_pct']:.0f} % (paper 48 %), "
                  f"pitch variance {fmt(o.get('pitch_variance_ratio_pct'), '.0f')} % (paper 59 %)."]
    if "blind" in rows and "optimised" in rows:
        b = rows["blind"]
        red = o.get("slip_reduction_pct")
        falls = sum(r["falls"] for r in rows.values())
        crossed = all(r["completed"] == r["runs"] for r in rows.values())
        yes = lambda ok: "met" if ok else "NOT met"  # noqa: E731
        lines += ["", f"Goals: optimised slips >= 90 % fewer than blind: {yes(red is not None and red >= 90)} "
                  f"({o['slips']} vs {b['slips']}); no falls: {yes(falls == 0)} ({falls}); every run crossed: "
                  f"{yes(crossed)}."]
    lines += ["", "## Runs", "",
              "| run | result | slips | edge touchdowns | distance (m) | roll var | pitch var | est. drift (m) "
              "| est. yaw drift (°) | est. roll/pitch RMS (°) | est. velocity RMS (m/s) | map RMSE (cm) | wall (s) |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in runs:
        if "slips" in r:
            m = r.get("map_rmse_m")
            lines.append(f"| {r['label']} | {r['result']} | {r['slips']} | {r['edge_touchdowns']}/{r['touchdowns']} | "
                         f"{r['distance']:.2f} | {r['roll_variance']:.2e} | {r['pitch_variance']:.2e} | "
                         f"{fmt(r.get('estimator_pos_drift_m'), '.3f')} | {fmt(r.get('estimator_yaw_drift_deg'), '.2f')} | "
                         f"{fmt(r.get('estimator_rp_rms_deg'), '.2f')} | {fmt(r.get('estimator_vel_rms'), '.3f')} | "
                         f"{fmt(None if m is None else m * 100, '.2f')} | {r['wall_time']:.0f} |")
        else:
            lines.append(f"| {r['label']} | {r['result']} (log: {r['log']}) | | | | | | | | | | | {r['wall_time']:.0f} |")
    if extra:
        lines += ["", extra]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", default=os.path.join(WS, "build", "experiment"))
    p.add_argument("--terrain", default=None, help="terrain file (default: hexapod_sim strips.yaml)")
    p.add_argument("--seeds", type=int, default=10)
    p.add_argument("--first-seed", type=int, default=1)
    p.add_argument("--modes", default="blind,optimised")
    p.add_argument("--profile", choices=PROFILES, default="realistic",
                   help="the simulator's sensor and actuator model (bullet_sim sensors/profile): realistic "
                        "(default) or ideal (exact sensors and actuators)")
    p.add_argument("--speed", type=float, default=0.15)
    p.add_argument("--distance", type=float, default=None,
                   help="walking distance [m] (default 4.5: the whole strips course; 2.4 with --demo)")
    p.add_argument("--sim-timeout", type=float, default=60.0, help="sim seconds allowed for the walk")
    p.add_argument("--wall-timeout", type=float, default=600.0)
    p.add_argument("--max-rtf", type=float, default=None,
                   help="cap on the lockstep real-time factor (default: stack.launch's, 1 with perception, "
                        "none blind; 0: no cap)")
    p.add_argument("--demo", action="store_true", help="one optimised run with rviz snapshots, one blind run")
    args = p.parse_args()
    if args.distance is None:
        args.distance = 2.4 if args.demo else 4.5
    if args.terrain is None:
        args.terrain = os.path.join(share_dir("hexapod_sim"), "config", "terrains", "strips.yaml")
    args.out = os.path.abspath(args.out)  # nodes run with ~/.ros as their working directory
    args.terrain = os.path.abspath(args.terrain)
    os.makedirs(args.out, exist_ok=True)
    terrains = os.path.join(args.out, "terrains")
    os.makedirs(terrains, exist_ok=True)

    runs = []
    if args.demo:
        args.seeds = 1
        terrain = seeded_terrain(args.terrain, args.first_seed, terrains)
        runs.append(run_once("optimised", terrain, args.first_seed, args.out, args, snapshots=4))
        runs.append(run_once("blind", terrain, args.first_seed, args.out, args))
        images = [os.path.join(args.out, f"walk_{i}.png") for i in range(4)]
        images = [i for i in images if os.path.exists(i)]
        extra = "## Snapshots\n\n" + "\n".join(f"![{os.path.basename(i)}]({os.path.basename(i)})" for i in images)
        if os.path.exists(os.path.join(args.out, "robot.png")):
            extra += "\n![robot model](robot.png)"
    else:
        for seed in range(args.first_seed, args.first_seed + args.seeds):
            terrain = seeded_terrain(args.terrain, seed, terrains)
            for mode in args.modes.split(","):
                runs.append(run_once(mode, terrain, seed, args.out, args))
        extra = ""
    rows = summarise(runs)
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump({"sensor_profile": args.profile, "summary": rows, "runs": runs}, f, indent=2)
    write_report(os.path.join(args.out, "report.md"), rows, runs, args, extra)
    failed = any("slips" not in r for r in runs)
    print(f"[experiment] report: {os.path.join(args.out, 'report.md')}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

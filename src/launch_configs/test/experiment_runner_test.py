#!/usr/bin/env python3
"""Tests of the experiment runner (scripts/experiment.py).

- Its modes' launch args, against walk_experiment.launch as built and against a launch file that declares
  the deterministic mode's args: the ablation is the optimised stack with max_adjustment:=0.001, the LM
  mode planner_solver:=lm, and an arg the launch file lacks is left out at its legacy value, an error at
  any other.
- --print-commands: one self-contained command per run, each naming its mode and seed.
- The merge, on synthetic run JSONs in two directories (two machines): the summary against sums and means
  computed here, a run twice with different results refused.
- Two short runs of the whole stack (0.3 m on flat ground, blind; in the wall-clock mode, and in the
  deterministic mode where walk_experiment.launch has it) with --jobs 2: both runs in
  the merged results.json with their summary, each run's recorded distance within one stride of the
  request, no contact message lost; the same per-run JSONs merged again from two directories give the same
  summary.

  experiment_runner_test.py [--xunit FILE] [--skip-stack]
"""
import argparse
import importlib.util
import io
import json
import os
import shlex
import shutil
import subprocess
import sys
import tempfile
import time
import traceback
import unittest
from xml.sax.saxutils import escape

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "scripts", "experiment.py")
spec = importlib.util.spec_from_file_location("experiment", SCRIPT)
experiment = importlib.util.module_from_spec(spec)
spec.loader.exec_module(experiment)

STACK = True


def fake_run(label, mode, seed, **kw):
    r = {"label": label, "terrain": "/x/strips_seed%d.yaml" % seed, "result": "completed", "fell": False,
         "slips": 0, "touchdowns": 100, "edge_touchdowns": 5, "roll_variance": 1e-4, "pitch_variance": 2e-4,
         "roll_max": 0.01, "pitch_max": 0.01, "distance": 4.5, "walk_time": 30.0, "mean_speed": 0.15,
         "sensor_profile": "realistic", "estimator_pos_drift_m": 0.01, "estimator_pos_drift_pct": 0.2,
         "estimator_yaw_drift_deg": 0.3, "map_rmse_m": None, "contact_msgs_dropped": 0,
         "mode": mode, "seed": seed, "wall": {"runner_time": 10.0, "host": "m1"},
         "settings": {"terrain": "/x/strips.yaml", "speed": 0.15, "distance": 4.5, "clock": "wall", "family": None}}
    r.update(kw)
    return r


class LaunchArgs(unittest.TestCase):
    def test_modes_with_the_deterministic_launch_args(self):
        declared = {"terrain", "blind", "clock", "planner_solver", "max_adjustment", "output"}
        self.assertEqual(experiment.launch_args("blind", "sim", declared), {"blind": "true", "clock": "sim"})
        # optimised: the planner's own solver and adjustment limit (planner.yaml)
        self.assertEqual(experiment.launch_args("optimised", "sim", declared), {"blind": "false", "clock": "sim"})
        self.assertEqual(experiment.launch_args("optimised_lm", "wall", declared),
                         {"blind": "false", "clock": "wall", "planner_solver": "lm"})
        # the ablation: map heights and frozen targets (the optimised stack), the optimisation at its minimum
        self.assertEqual(experiment.launch_args("ablation", "sim", declared),
                         {"blind": "false", "clock": "sim", "max_adjustment": "0.001"})

    def test_args_the_launch_file_lacks(self):
        declared = {"terrain", "blind", "output"}
        self.assertEqual(experiment.launch_args("blind", "wall", declared), {"blind": "true"})
        self.assertEqual(experiment.launch_args("optimised", "wall", declared), {"blind": "false"})
        for mode, clock in (("blind", "sim"), ("optimised_lm", "wall"), ("ablation", "wall")):
            with self.assertRaises(experiment.LaunchArgError, msg=f"{mode} {clock}"):
                experiment.launch_args(mode, clock, declared)

    def test_the_built_launch_file(self):
        declared = experiment.declared_launch_args(experiment.launch_file())
        for name in ("terrain", "blind", "output", "label", "speed", "distance", "timeout", "sensor_profile"):
            self.assertIn(name, declared)
        args = experiment.launch_args("ablation", "wall", declared | {"max_adjustment"})
        self.assertEqual(args["max_adjustment"], "0.001")


class PrintCommands(unittest.TestCase):
    def test_one_command_per_run(self):
        out = tempfile.mkdtemp(prefix="runner_test_cmds_")
        try:
            buf = io.StringIO()
            stdout, sys.stdout = sys.stdout, buf
            try:
                rc = experiment.main(["--print-commands", "--modes", "blind,optimised", "--seeds", "3",
                                      "--first-seed", "4", "--clock", "wall", "--out", out, "--distance", "0.3"])
            finally:
                sys.stdout = stdout
            self.assertEqual(rc, 0)
            lines = [l for l in buf.getvalue().splitlines() if l.strip()]
            self.assertEqual(len(lines), 6)
            ones = []
            for line in lines:
                argv = shlex.split(line)
                self.assertEqual(argv[:2], ["bash", "-c"])
                inner = shlex.split(argv[2].split("exec ", 1)[1])
                self.assertIn("ws_source_install", argv[2])  # self-contained: it sources the workspace
                i = inner.index("--one")
                ones.append(inner[i + 1])
                self.assertEqual(inner[inner.index("--out") + 1], out)
                self.assertEqual(inner[inner.index("--clock") + 1], "wall")
                self.assertEqual(float(inner[inner.index("--distance") + 1]), 0.3)
            self.assertEqual(ones, ["blind:4", "optimised:4", "blind:5", "optimised:5", "blind:6", "optimised:6"])
            self.assertFalse([f for f in os.listdir(out) if f.endswith(".json")], "printing ran something")
        finally:
            shutil.rmtree(out)


class Merge(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="runner_test_merge_")
        self.a, self.b, self.out = (os.path.join(self.tmp, d) for d in ("a", "b", "out"))
        for d in (self.a, self.b):
            os.makedirs(d)
        self.runs = [
            fake_run("blind_seed1", "blind", 1, slips=12, touchdowns=300, edge_touchdowns=60, roll_variance=1.6e-3),
            fake_run("blind_seed2", "blind", 2, slips=20, touchdowns=290, edge_touchdowns=50, roll_variance=1.2e-3,
                     fell=True, result="fell"),
            fake_run("optimised_seed1", "optimised", 1, slips=1, touchdowns=310, edge_touchdowns=6,
                     roll_variance=5e-5, map_rmse_m=0.002),
            fake_run("optimised_seed2", "optimised", 2, slips=0, touchdowns=305, edge_touchdowns=7,
                     roll_variance=7e-5, map_rmse_m=0.001),
        ]
        for i, r in enumerate(self.runs):  # two "machines"
            with open(os.path.join(self.a if i % 2 == 0 else self.b, r["label"] + ".json"), "w") as f:
                json.dump(r, f)
        # a run JSON of today's node alone (no runner keys): mode and seed come from its label
        legacy = {k: v for k, v in fake_run("ablation_seed3", "ablation", 3, slips=9).items()
                  if k not in ("mode", "seed", "wall", "settings")}
        with open(os.path.join(self.b, "ablation_seed3.json"), "w") as f:
            json.dump(legacy, f)
        with open(os.path.join(self.b, "results.json"), "w") as f:  # not a run: ignored
            json.dump({"summary": {}, "runs": []}, f)

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def test_summary_of_two_directories(self):
        self.assertEqual(experiment.main(["--merge", self.a, self.b, "--out", self.out]), 0)
        with open(os.path.join(self.out, "results.json")) as f:
            doc = json.load(f)
        self.assertEqual([r["label"] for r in doc["runs"]],
                         ["blind_seed1", "optimised_seed1", "blind_seed2", "optimised_seed2", "ablation_seed3"])
        s = doc["summary"]
        self.assertEqual(sorted(s), ["ablation", "blind", "optimised"])
        self.assertEqual(s["blind"]["runs"], 2)
        self.assertEqual(s["blind"]["completed"], 1)
        self.assertEqual(s["blind"]["falls"], 1)
        self.assertEqual(s["blind"]["slips"], 32)
        self.assertEqual(s["blind"]["edge_touchdowns"], 110)
        self.assertEqual(s["blind"]["touchdowns"], 590)
        self.assertAlmostEqual(s["blind"]["roll_variance"], (1.6e-3 + 1.2e-3) / 2)
        self.assertEqual(s["optimised"]["slips"], 1)
        self.assertAlmostEqual(s["optimised"]["slip_reduction_pct"], 100 * (1 - 1 / 32))
        self.assertAlmostEqual(s["optimised"]["roll_variance_ratio_pct"], 100 * 6e-5 / 1.4e-3)
        self.assertAlmostEqual(s["optimised"]["map_rmse_m_median"], 0.0015)
        self.assertEqual(s["ablation"]["runs"], 1)
        self.assertEqual(s["ablation"]["slips"], 9)
        with open(os.path.join(self.out, "report.md")) as f:
            report = f.read()
        for label in ("blind_seed1", "optimised_seed2", "ablation_seed3"):
            self.assertIn(f"| {label} |", report)
        self.assertIn("| blind | 2 | 1 | 1 | 32 | 110/590 |", report)

    def test_a_run_twice_with_different_results_is_refused(self):
        r = dict(self.runs[0], slips=13)
        with open(os.path.join(self.b, r["label"] + ".json"), "w") as f:
            json.dump(r, f)
        with self.assertRaises(ValueError):
            experiment.main(["--merge", self.a, self.b, "--out", self.out])

    def test_a_stub_does_not_replace_a_result(self):
        stub = {"label": "blind_seed1", "result": "wall timeout", "mode": "blind", "seed": 1,
                "wall": {"runner_time": 600.0}}
        with open(os.path.join(self.b, "blind_seed1.json"), "w") as f:
            json.dump(stub, f)
        runs = experiment.collect([self.a, self.b])
        self.assertEqual(next(r for r in runs if r["label"] == "blind_seed1")["slips"], 12)


class TwoRunsOfTheStack(unittest.TestCase):
    """experiment.py --jobs 2 on two short blind runs, then --merge of their JSONs from two directories; in
    the wall-clock mode (the walk_experiment recorder) and, where walk_experiment.launch has it, the
    deterministic mode."""

    def test_jobs_and_merge_wall_clock(self):
        self.jobs_and_merge("wall")

    def test_jobs_and_merge_sim_clock(self):
        if "clock" not in experiment.declared_launch_args(experiment.launch_file()):
            self.skipTest("walk_experiment.launch has no clock arg")
        self.jobs_and_merge("sim")

    def jobs_and_merge(self, clock):
        if not STACK:
            self.skipTest("--skip-stack")
        out = tempfile.mkdtemp(prefix="runner_test_stack_")
        try:
            flat = os.path.join(experiment.share_dir("hexapod_sim"), "config", "terrains", "flat.yaml")
            distance = 0.3
            t0 = time.time()
            proc = subprocess.run([sys.executable, SCRIPT, "--terrain", flat, "--modes", "blind", "--seeds", "2",
                                   "--distance", str(distance), "--clock", clock, "--jobs", "2",
                                   "--sim-timeout", "30", "--wall-timeout", "100", "--out", out],
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=110)
            wall = time.time() - t0
            print(proc.stdout)
            self.assertEqual(proc.returncode, 0, proc.stdout[-3000:])
            progress = [l for l in proc.stdout.splitlines() if "ETA" in l]
            self.assertEqual(len(progress), 2, "a progress line per run")
            with open(os.path.join(out, "results.json")) as f:
                doc = json.load(f)
            self.assertEqual(sorted(r["label"] for r in doc["runs"]), ["blind_seed1", "blind_seed2"])
            b = doc["summary"]["blind"]
            self.assertEqual((b["runs"], b["completed"], b["falls"], b["no_result"]), (2, 2, 0, 0))
            self.assertEqual(b["slips"], sum(r["slips"] for r in doc["runs"]))
            self.assertEqual(b["touchdowns"], sum(r["touchdowns"] for r in doc["runs"]))
            for r in doc["runs"]:
                self.assertEqual(r["result"], "completed")
                self.assertGreater(r["touchdowns"], 0)
                self.assertAlmostEqual(r["distance"], distance, delta=experiment.STRIDE)
                self.assertGreaterEqual(r["distance"], distance)
                self.assertEqual(r["contact_msgs_dropped"], 0)
                self.assertEqual(r["settings"]["clock"], clock)
            # the two ran at once: the invocation took clearly less than the runs one after the other
            walls = [r["wall_time"] for r in doc["runs"]]
            print(f"run wall times {walls}, invocation {wall:.1f} s")
            self.assertLess(wall, sum(walls) - 0.5 * min(walls))
            # merged again from two "machines"
            a, bdir, merged = (os.path.join(out, d) for d in ("m1", "m2", "merged"))
            os.makedirs(a)
            os.makedirs(bdir)
            shutil.copy(os.path.join(out, "blind_seed1.json"), a)
            shutil.copy(os.path.join(out, "blind_seed2.json"), bdir)
            self.assertEqual(experiment.main(["--merge", a, bdir, "--out", merged]), 0)
            with open(os.path.join(merged, "results.json")) as f:
                again = json.load(f)
            self.assertEqual(again["summary"], doc["summary"])
        finally:
            shutil.rmtree(out, ignore_errors=True)


def write_xunit(path, result, cases):
    failures = {t.id(): tb for t, tb in result.failures + result.errors}
    skipped = {t.id(): why for t, why in result.skipped}
    with open(path, "w") as out:
        out.write('<?xml version="1.0" encoding="UTF-8"?>\n')
        out.write(f'<testsuite name="experiment_runner" tests="{len(cases)}" failures="{len(failures)}" '
                  f'errors="0" skipped="{len(skipped)}">\n')
        for t in cases:
            cls, name = t.id().rsplit(".", 2)[-2:]
            out.write(f'  <testcase classname="experiment_runner.{escape(cls)}" name="{escape(name)}">\n')
            if t.id() in failures:
                out.write(f'    <failure message="failed">{escape(failures[t.id()])}</failure>\n')
            elif t.id() in skipped:
                out.write(f'    <skipped message="{escape(skipped[t.id()], {chr(34): "&quot;"})}"/>\n')
            out.write("  </testcase>\n")
        out.write("</testsuite>\n")


def main():
    global STACK
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--xunit")
    ap.add_argument("--skip-stack", action="store_true", help="leave out the two runs of the stack")
    args = ap.parse_args()
    STACK = not args.skip_stack
    suite = unittest.TestSuite()
    loader = unittest.TestLoader()
    for cls in (LaunchArgs, PrintCommands, Merge, TwoRunsOfTheStack):
        suite.addTests(loader.loadTestsFromTestCase(cls))
    cases = list(suite)
    try:
        result = unittest.TextTestRunner(verbosity=2, stream=sys.stdout).run(suite)
    except Exception:  # noqa: BLE001 - a crash of the runner is a failed test, with its traceback
        traceback.print_exc()
        raise
    if args.xunit:
        os.makedirs(os.path.dirname(os.path.abspath(args.xunit)), exist_ok=True)
        write_xunit(args.xunit, result, cases)
    return 0 if result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env bash
# Runs every installed benchmark (install/lib/<pkg>/*_bench), prints their `BENCH <name> key=value ...`
# lines, and writes them as JSON to build/bench/results.json (plus each bench's full log).
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
ws_enter_install
out=build/bench
mkdir -p "$out"
: >"$out/bench.txt"
status=0
shopt -s nullglob
for exe in install/lib/*/*_bench; do
  [[ -x $exe ]] || continue
  name=$(basename "$exe")
  echo "[bench] $exe" >&2
  if ! "$exe" >"$out/$name.log" 2>&1; then
    echo "[bench] $name FAILED (see $out/$name.log)" >&2
    status=1
  fi
  grep -E '^BENCH ' "$out/$name.log" | tee -a "$out/bench.txt"
done
/usr/bin/python3 - "$out/bench.txt" "$out/results.json" <<'PY'
import json, platform, subprocess, sys
rows = []
for line in open(sys.argv[1]):
    parts = line.split()
    if len(parts) < 2 or parts[0] != "BENCH":
        continue
    vals = {}
    for kv in parts[2:]:
        k, _, v = kv.partition("=")
        try:
            vals[k] = float(v)
        except ValueError:
            vals[k] = v
    rows.append({"name": parts[1], "values": vals})
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
machine = {"cpu": cpu, "cores": subprocess.check_output(["nproc"]).decode().strip(), "kernel": platform.release()}
json.dump({"machine": machine, "results": rows}, open(sys.argv[2], "w"), indent=2)
print(f"[bench] {len(rows)} figures written to {sys.argv[2]}", file=sys.stderr)
PY
exit $status

#!/usr/bin/env bash
# The default coupled scene (scenes/coupled_plate.prm: the test-3 bag on the composite coupon)
# on every rung of the ladder, one after the other on one core each, and a table of what each
# gives and costs: bash scripts/bench-coupled.sh OUT [BIN]. The bag and its cube are the same
# for every rung (cached after the first), and so is the modal rung's reduction: its wall time
# is that of a cached reduction once it has run (the first run makes it, about 20 s).
set -euo pipefail
out=${1:?usage: bench-coupled.sh OUT [path/to/softimpact]}
bin=${2:-build/bin/softimpact}
scene=scenes/coupled_plate.prm
mkdir -p "$out"
rungs=("rigid plane:1" "spring mass:1" "modal plate:1" "plate:1")
printf 'rung,rate,wall_s,loop_s,steps,peak_N,t_max_ms,impulse_Ns,ledger_error,max_deflection_mm\n' > "$out/bench.csv"
for r in "${rungs[@]}"; do
  type=${r%%:*}
  rate=${r##*:}
  dir="$out/${type// /_}"
  start=$(date +%s.%N)
  "$bin" run "$scene" --target "$type" --rate "$rate" --out "$dir" > "$dir.log" 2>&1
  end=$(date +%s.%N)
  /usr/bin/python3 - "$dir" "$type" "$rate" "$start" "$end" >> "$out/bench.csv" <<'PY'
import csv, sys
d, rung, rate, t0, t1 = sys.argv[1:6]
s = next(csv.DictReader(open(d + "/summary.csv")))
F, T, E = 1.0471975511966e4, 1e-6, 1.0471975511966e4 * 1e-3  # force, time, energy scales
w = 0.0
try:
    w = max(float(r["w_m"]) for r in csv.DictReader(open(d + "/deflection.csv"))) * 1e3
except FileNotFoundError:
    pass
led = list(csv.DictReader(open(d + "/energy.csv")))
e0, einc = float(led[0]["total"]), float(s["E_incident"])
err = max(abs(float(l["total"]) - e0) for l in led) / einc
print(f'{rung},{rate},{float(t1) - float(t0):.1f},{float(s["wall_seconds"]):.2f},{s["steps"]},{float(s["peak_force"]) * F:.1f},'
      f'{float(s["t_max"]) * T * 1e3:.4f},{float(s["impulse"]) * F * T:.6f},{err:.2e},{w:.4f}')
PY
done
column -s, -t "$out/bench.csv"
plots=("$out/coupling_rungs.png" 10471.975511966 1e-6
       "test-3 bag (R = 23 mm, 20 m/s) on the 4 mm composite coupon, every rung")
for r in "${rungs[@]}"; do
  type=${r%%:*}
  plots+=("$out/${type// /_}" "$type (every ${r##*:} step(s))")
done
/usr/bin/python3 "$(dirname "$0")/../apps/plots/plot_coupling.py" "${plots[@]}" && echo "wrote $out/coupling_rungs.png"

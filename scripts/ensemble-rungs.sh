#!/usr/bin/env bash
# The default coupled scene (scenes/coupled_plate.prm) over bag seeds, on every rung of the
# ladder, and each rung's difference from the full plate (mean over the seeds, standard error),
# the measurement behind auto's rule (docs/coupling.md): 
#   bash scripts/ensemble-rungs.sh OUT SEED... [-- path/to/softimpact]
# Two runs at a time (the machine's two cores). A seed's bag is compacted once (cached); runs
# already in OUT are kept. Writes OUT/ladder_ensemble.csv and OUT/ladder_ensemble.png.
set -euo pipefail
out=${1:?usage: ensemble-rungs.sh OUT SEED... [-- path/to/softimpact]}
shift
seeds=()
bin=build/bin/softimpact
while [ $# -gt 0 ]; do
  if [ "$1" = "--" ]; then bin=$2; break; fi
  [[ $1 =~ ^[0-9]+$ ]] || { echo "ensemble-rungs.sh: seed '$1' is not a whole number" >&2; exit 2; }
  seeds+=("$1")
  shift
done
[ ${#seeds[@]} -ge 2 ] || { echo "ensemble-rungs.sh: give at least two seeds" >&2; exit 2; }
scene=$(pwd)/scenes/coupled_plate.prm
mkdir -p "$out"
run_seed() {
  local seed=$1
  { cat "$scene"; printf 'subsection Impactor\n  set Seed = %s\nend\n' "$seed"; } > "$out/scene_$seed.prm"
  for t in 'rigid plane' 'spring mass' 'modal plate' plate; do
    local d="$out/${seed}_${t// /_}"
    [ -f "$d/summary.csv" ] && continue
    "$bin" run "$out/scene_$seed.prm" --target "$t" --out "$d" > "$d.log" 2>&1 ||
      { echo "seed $seed, $t failed: $d.log" >&2; return 1; }
  done
}
# The modal reduction is made once and cached before the seeds share it.
run_seed "${seeds[0]}"
for ((k = 1; k < ${#seeds[@]}; k += 2)); do
  run_seed "${seeds[k]}" &
  pid=$!
  if [ $((k + 1)) -lt ${#seeds[@]} ]; then run_seed "${seeds[k + 1]}"; fi
  wait "$pid" # a failed seed in the background fails the script too
done
/usr/bin/python3 "$(dirname "$0")/../apps/plots/plot_ladder_ensemble.py" "$out" "${seeds[@]}"

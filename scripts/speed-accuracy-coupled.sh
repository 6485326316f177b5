#!/usr/bin/env bash
# Speed against accuracy on the default coupled scene, measured on what survives the bag's
# chaos: over bag seeds, each setting's peak force, pulse, impulse and largest deflection
# against the finest setting's (mean of the per-seed differences and its standard error: the
# chaos floor), the ledger's error (deterministic: it shows the order), and the wall time.
# Knobs: the DEM step on the rigid plane, the coupling rate on the modal rung, the plate's mesh
# on the full plate, and the rung itself against the full plate (docs/coupled_experiment.md):
#   bash scripts/speed-accuracy-coupled.sh OUT SEED... [--meshes 6x4,12x8,24x16]
#        [--knobs dt,rate,mesh,rung] [-- path/to/softimpact]
# Two runs at a time; runs already in OUT are kept. Then apps/plots/plot_speed_accuracy_coupled.py
# writes OUT/speed_accuracy_coupled.csv and .png.
set -euo pipefail
out=${1:?usage: speed-accuracy-coupled.sh OUT SEED... [--meshes LIST] [-- path/to/softimpact]}
shift
seeds=()
bin=build/bin/softimpact
meshes=6x4,12x8
knobs=dt,rate,mesh,rung
while [ $# -gt 0 ]; do
  case $1 in
    --) bin=$2; break ;;
    --meshes) meshes=${2:?--meshes needs a list}; shift 2; continue ;;
    --knobs) knobs=${2:?--knobs needs a list}; shift 2; continue ;;
  esac
  [[ $1 =~ ^[0-9]+$ ]] || { echo "speed-accuracy-coupled.sh: seed '$1' is not a whole number" >&2; exit 2; }
  seeds+=("$1")
  shift
done
[ ${#seeds[@]} -ge 2 ] || { echo "speed-accuracy-coupled.sh: give at least two seeds" >&2; exit 2; }
here=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out"

# One setting: OUT/<name>/scene.prm (the default scene plus the extra lines), a run per seed.
setting() {
  local name=$1 target=$2 extra=$3
  mkdir -p "$out/$name"
  { cat "$here/scenes/coupled_plate.prm"; printf 'subsection Run\n  set Snapshots = false\nend\n'
    printf '%b' "$extra"; } > "$out/$name/scene.prm"
  jobs_list+=("$name|$target")
}
jobs_list=()
IFS=, read -r -a knob_list <<< "$knobs"
for k in "${knob_list[@]}"; do
  case $k in
    dt)
      for dt in 0.025 0.05 0.1 0.2; do
        setting "dt_$dt" "rigid plane" "subsection Run\n  set Time step = $dt\nend\n"
      done ;;
    rate)
      for n in 1 2 3; do
        setting "rate_$n" "modal plate" "subsection Target\n  set Coupling rate = $n\nend\n"
      done ;;
    mesh)
      IFS=, read -r -a mesh_list <<< "$meshes"
      for m in "${mesh_list[@]}"; do
        [[ $m =~ ^([0-9]+)x([0-9]+)$ ]] || { echo "speed-accuracy-coupled.sh: mesh '$m' is not NXxNY" >&2; exit 2; }
        printf 'subsection Mesh\n  set Cells x = %s\n  set Cells y = %s\nend\n' \
          "${BASH_REMATCH[1]}" "${BASH_REMATCH[2]}" > "$out/plate_$m.prm"
        setting "mesh_$m" plate "subsection Target\n  set Plate file = $out/plate_$m.prm\nend\n"
      done ;;
    rung) # the scene's own plate, every rung
      setting rung_plate plate ""
      setting rung_modal "modal plate" ""
      setting rung_spring "spring mass" ""
      setting rung_rigid "rigid plane" "" ;;
    *) echo "speed-accuracy-coupled.sh: knob '$k' is not one of dt, rate, mesh, rung" >&2; exit 2 ;;
  esac
done

run_one() {
  local name=${1%%|*} target=${1#*|} seed=$2
  local d="$out/$name/seed$seed"
  [ -f "$d/summary.csv" ] && return 0
  "$bin" run "$out/$name/scene.prm" --target "$target" --seed "$seed" --out "$d" > "$d.log" 2>&1 ||
    { echo "speed-accuracy-coupled.sh: $name seed $seed failed: $d.log" >&2; return 1; }
}
# The modal reductions and cubes are made once, before two runs share them.
run_one "${jobs_list[0]}" "${seeds[0]}"
for j in "${jobs_list[@]}"; do [[ $j == rate_1* || $j == rung_modal* ]] && run_one "$j" "${seeds[0]}"; done
tasks=()
for j in "${jobs_list[@]}"; do for s in "${seeds[@]}"; do tasks+=("$j"$'\t'"$s"); done; done
for ((k = 0; k < ${#tasks[@]}; k += 2)); do
  IFS=$'\t' read -r a sa <<< "${tasks[k]}"
  run_one "$a" "$sa" &
  pid=$!
  if [ $((k + 1)) -lt ${#tasks[@]} ]; then
    IFS=$'\t' read -r b sb <<< "${tasks[k + 1]}"
    run_one "$b" "$sb"
  fi
  wait "$pid"
done
/usr/bin/python3 "$here/apps/plots/plot_speed_accuracy_coupled.py" "$out"

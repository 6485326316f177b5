#!/usr/bin/env bash
# The threshold speed of damage onset against the plate's thickness (docs/damage.md): the
# default coupled scene's bag on the composite coupon at 1, 2, 4 and 6 mm (scenes/plates/),
# `softimpact threshold` on each over the given bag seeds:
#   bash scripts/threshold-study.sh OUT SEED... [--mode M] [--speeds LO,HI] [--resolution DV]
#        [--target plate|modal] [-- path/to/softimpact]
# Speeds by default per thickness (1 mm: 2,30; 2 mm: 5,80; 4 mm: 10,80; 6 mm: 20,120 m/s: the
# full plate's run diverges at 50 m/s on the 1 mm coupon); --speeds: the same for all.
# --target modal: the trials on the modal rung (its stresses, docs/damage.md); default the
# full plate.
# Writes OUT/composite_<h>mm/ (threshold.csv, report.md, seed<N>/); a thickness whose folder
# is complete is kept. Then studies/plots/plot_threshold_study.py charts them beside the
# delamination threshold loads of a point impact.
set -euo pipefail
out=${1:?usage: threshold-study.sh OUT SEED... [-- path/to/softimpact]}
shift
seeds=()
bin=build/bin/softimpact
mode=any
speeds=
resolution=2
target=plate
while [ $# -gt 0 ]; do
  case $1 in
    --) bin=$2; break ;;
    --mode) mode=${2:?--mode needs a mode}; shift 2; continue ;;
    --speeds) speeds=${2:?--speeds needs LO,HI}; shift 2; continue ;;
    --resolution) resolution=${2:?--resolution needs a speed}; shift 2; continue ;;
    --target)
      case ${2:-} in
        plate) target=plate ;;
        modal) target="modal plate" ;;
        *) echo "threshold-study.sh: --target '${2:-}': allowed plate, modal" >&2; exit 2 ;;
      esac
      shift 2; continue ;;
  esac
  [[ $1 =~ ^[0-9]+$ ]] || { echo "threshold-study.sh: seed '$1' is not a whole number" >&2; exit 2; }
  seeds+=("$1")
  shift
done
[ ${#seeds[@]} -ge 1 ] || { echo "threshold-study.sh: give at least one seed" >&2; exit 2; }
here=$(cd "$(dirname "$0")/.." && pwd)
list=$(IFS=,; echo "${seeds[*]}")
mkdir -p "$out"
for h in 1 2 4 6; do
  dir="$out/composite_${h}mm"
  [ -f "$dir/threshold.csv" ] && continue
  scene="$out/composite_${h}mm.prm"
  if [ "$h" = 4 ]; then
    cp "$here/scenes/coupled_plate.prm" "$scene"
  else
    { cat "$here/scenes/coupled_plate.prm"
      printf 'subsection Target\n  set Plate file = %s\nend\n' "$here/scenes/plates/composite_${h}mm.prm"
    } > "$scene"
  fi
  case $h in 1) range=2,30 ;; 2) range=5,80 ;; 4) range=10,80 ;; 6) range=20,120 ;; esac
  start=$(date +%s)
  "$bin" threshold --out "$dir" --scene "$scene" --mode "$mode" --speeds "${speeds:-$range}" \
    --resolution "$resolution" --seeds "$list" --target "$target"
  echo "composite_${h}mm: $(( $(date +%s) - start )) s" | tee -a "$out/wall_times.txt"
done
plots="$(dirname "$bin")/../share/softimpact"
/usr/bin/python3 "$plots/plot_threshold_study.py" "$out" "$out/threshold_study.png" || true

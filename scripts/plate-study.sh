#!/usr/bin/env bash
# When does the plate matter: the default coupled scene's bag at one speed on the four plates
# of the stiffness study (the 4 mm composite coupon, the same laminate at 2 and 1 mm, a 2 mm
# aluminium coupon; scenes/plates/), over bag seeds, on the rigid plane and every rung
# (`softimpact coupled --seeds`). docs/coupled_experiment.md:
#   bash scripts/plate-study.sh OUT SPEED SEED... [--plates P1,P2] [--tolerance T]
#        [-- path/to/softimpact]
# SPEED non-dimensional (r_moy / T_c: 0.02 is 20 m/s); --plates: other plate files of
# scenes/plates/ (the held-out scenes); --tolerance: Target/Tolerance, the error auto accepts.
# Writes OUT/<plate>_v<SPEED>/ (report.md, ensemble.csv, criteria.csv, seed<N>/); a plate
# whose folder is complete is kept. Then apps/plots/plot_plate_study.py charts every folder.
set -euo pipefail
out=${1:?usage: plate-study.sh OUT SPEED SEED... [-- path/to/softimpact]}
speed=${2:?usage: plate-study.sh OUT SPEED SEED... [-- path/to/softimpact]}
shift 2
[[ $speed =~ ^0?\.[0-9]+$ ]] || { echo "plate-study.sh: speed '$speed' is not a number in (0, 1)" >&2; exit 2; }
seeds=()
bin=build/bin/softimpact
plates=composite_4mm,composite_2mm,composite_1mm,aluminium_2mm
tolerance=0.01
while [ $# -gt 0 ]; do
  case $1 in
    --) bin=$2; break ;;
    --plates) plates=${2:?--plates needs a list}; shift 2; continue ;;
    --tolerance) tolerance=${2:?--tolerance needs a number}; shift 2; continue ;;
  esac
  [[ $1 =~ ^[0-9]+$ ]] || { echo "plate-study.sh: seed '$1' is not a whole number" >&2; exit 2; }
  seeds+=("$1")
  shift
done
[[ $tolerance =~ ^0?\.[0-9]+$ ]] || { echo "plate-study.sh: tolerance '$tolerance' is not a number in (0, 1)" >&2; exit 2; }
[ ${#seeds[@]} -ge 2 ] || { echo "plate-study.sh: give at least two seeds" >&2; exit 2; }
here=$(cd "$(dirname "$0")/.." && pwd)
list=$(IFS=,; echo "${seeds[*]}")
mkdir -p "$out"
IFS=, read -r -a plate_list <<< "$plates"
for plate in "${plate_list[@]}"; do
  [ "$plate" = composite_4mm ] || [ -f "$here/scenes/plates/$plate.prm" ] ||
    { echo "plate-study.sh: no scenes/plates/$plate.prm" >&2; exit 2; }
  dir="$out/${plate}_v$speed"
  [ -f "$dir/report.md" ] && continue
  scene="$out/${plate}_v$speed.prm"
  {
    cat "$here/scenes/coupled_plate.prm"
    printf 'subsection Run\n  set Impact speed = %s\nend\n' "$speed"
    printf 'subsection Target\n  set Tolerance = %s\nend\n' "$tolerance"
    printf 'subsection Run\n  set Snapshots = false\nend\n' # no ParaView series: 1 GB a plate
    # The 4 mm coupon is the plate file's default.
    if [ "$plate" != composite_4mm ]; then
      printf 'subsection Target\n  set Plate file = %s\nend\n' "$here/scenes/plates/$plate.prm"
    fi
  } > "$scene"
  echo "plate-study: $plate at $speed"
  "$bin" coupled --scene "$scene" --seeds "$list" --out "$dir" > "$dir.log" 2>&1 ||
    { echo "plate-study: $plate failed: $dir.log" >&2; exit 1; }
done
/usr/bin/python3 "$here/apps/plots/plot_plate_study.py" "$out"

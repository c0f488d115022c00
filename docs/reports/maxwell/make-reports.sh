#!/usr/bin/env bash
# Regenerates the checked-in reports of the electromagnetics demos
# (docs/maxwell.md): for each case a CSV (one row per run), a
# work-precision SVG (error against total run time) and the text output;
# for a few, the field as VTU (ParaView) and an SVG slice of |E|.
#
#   docs/reports/maxwell/make-reports.sh [path/to/dec]
#
# Timings are of the machine it runs on; docs/maxwell.md says which.
# Takes about five minutes on two cores.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
top=$(cd "$here/../../.." && pwd)
dec=$(realpath "${1:-$top/build/apps/dec}")
# From the top of the checkout, so that the reports name meshes/... only.
cd "$top"
meshes=meshes
out=docs/reports/maxwell

run() {  # NAME ARGS...: dec maxwell ARGS --csv NAME.csv --plot NAME.svg > NAME.txt
  local name=$1
  shift
  echo "== $name: dec maxwell $*"
  # A case may fail on purpose (the refusals, the unstable step): keep going.
  local base=$out/$name
  "$dec" maxwell "$@" --quiet --csv "$base.csv" --plot "$base.svg" > "$base.txt" 2> "$base.stderr" || true
  cat "$base.txt"
  if [ -s "$base.stderr" ]; then cat "$base.stderr"; else rm -f "$base.stderr"; fi
}

# Resonances: the unit cube on both splits (Yee exact), the square, the
# three factorisations of K − σM as curves.
run cavity-cube cavity --n 4 --refine 2 --solver cholmod,umfpack,ldlt
run cavity-cube-ex42 cavity --split ex42 --n 4 --refine 2
run cavity-square cavity --domain square --n 8 --refine 3 --solver cholmod,umfpack,ldlt
run cavity-cube-galerkin cavity --star galerkin --n 4 --refine 2 --solver cholmod,umfpack
# Stiff and extreme cases.
run cavity-jittered cavity --n 4 --refine 2 --jitter 0.3
run cavity-jittered-galerkin cavity --n 4 --refine 2 --jitter 0.3 --star galerkin
run cavity-slab-1e4 cavity --material slab --permittivity 1e4 --n 4 --refine 2
run cavity-slab-1e4-galerkin cavity --material slab --permittivity 1e4 --n 4 --refine 2 --star galerkin
run cavity-sphere-1e4 cavity --material sphere --permittivity 1e4 --n 4 --refine 2
run cavity-hollow-ball cavity "$meshes/hollow-ball-lloyd.mesh" --modes 8
run cavity-ball cavity "$meshes/ball.mesh"
run cavity-ball-galerkin cavity "$meshes/ball.mesh" --star galerkin
# Pictures of a mode: the first cube mode (box(12)) and the fourth-ish of the square.
run mode-cube cavity --n 12 --refine 0 --vtu "$out/mode-cube.vtu" --slice "$out/mode-cube-slice.svg"
run mode-square cavity --domain square --n 32 --refine 0 --vtu "$out/mode-square.vtu" --slice "$out/mode-square-slice.svg"

# Time domain: Δt fractions of the certified bound (one curve), a long
# run, the material slab, the step above the bound refused and forced.
run pulse pulse --n 4 --dt-fraction 0.9,0.5,0.25,0.1 --steps 100000 --slice "$out/pulse-slice.svg"
run pulse-current pulse --n 4 --excitation current --dt-fraction 0.9,0.5,0.25 --steps 100000
run pulse-long pulse --n 3 --dt-fraction 0.9 --steps 1000000
# The dielectric modes are ~100 times slower than the bound (set by the
# vacuum half): 3·10^6 steps resolve them.
run pulse-slab-1e4 pulse --material slab --permittivity 1e4 --n 4 --dt-fraction 0.9,0.5 --steps 3000000
run pulse-jittered-galerkin pulse --n 4 --jitter 0.3 --star galerkin --dt-fraction 0.9,0.5 --steps 100000
run pulse-jittered pulse --n 4 --jitter 0.3 --steps 1000
run pulse-above-bound pulse --n 4 --dt-fraction 1.01 --steps 100000
run pulse-above-bound-forced pulse --n 4 --dt-fraction 1.01 --steps 100000 --force

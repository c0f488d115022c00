#!/usr/bin/env bash
# Regenerates the checked-in reports of the harmonic demos (docs/harmonic.md):
# for each case a CSV (one row per run), a work-precision SVG (error
# against total run time, one curve per solver) and the text output.
#
#   docs/reports/harmonic/make-reports.sh [path/to/dec]
#
# Timings are of the machine it runs on; docs/harmonic.md says which.
# Takes about five minutes on two cores.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
top=$(cd "$here/../../.." && pwd)
dec=$(realpath "${1:-$top/build/apps/dec}")
# From the top of the checkout, so that the reports name meshes/... only.
cd "$top"
meshes=meshes
out=docs/reports/harmonic

run() {  # NAME ARGS...: dec harmonic ARGS --csv NAME.csv --plot NAME.svg > NAME.txt
  local name=$1
  shift
  echo "== $name: dec harmonic $*"
  # A case may fail its checks on purpose (the stiff cases): keep going.
  local base=$out/$name
  rm -f "$base.csv" "$base.svg" "$base.txt" "$base.stderr"  # a refused case leaves none of the old ones
  "$dec" harmonic "$@" --quiet --csv "$base.csv" --plot "$base.svg" > "$base.txt" 2> "$base.stderr" || true
  cat "$base.txt"
  if [ -s "$base.stderr" ]; then cat "$base.stderr"; else rm -f "$base.stderr"; fi
}

# The default cases.
run poisson poisson --refine 4 --solver cholmod,umfpack,cg,cg-ic
run laplace-layered laplace --coefficient layered --contrast 1e6 --refine 3 --solver cholmod,umfpack,cg
run spectrum spectrum --refine 4 --solver cholmod,umfpack,ldlt
run hodge hodge --refine 2 --solver cg,spqr
run hodge-solid-torus hodge "$meshes/solid-torus-lloyd.mesh" --solver cg,spqr
run hodge-hollow-ball hodge "$meshes/hollow-ball-lloyd.mesh" --solver cg,spqr
run hodge-solid-torus-galerkin hodge "$meshes/solid-torus.mesh" --star galerkin

# Stiff and extreme cases (docs/harmonic.md, "Stiff and extreme cases"):
# the circumcentric diagonal star asked for (the default, automatic,
# would leave it where it is not positive), against the Galerkin star.
run poisson-jittered poisson --jitter 0.3 --solver cholmod,cg --star diagonal
run poisson-jittered-galerkin poisson --jitter 0.3 --star galerkin --solver cholmod,cg
run poisson-obtuse poisson "$meshes/ball.mesh" --refine 2 --solver cholmod,cg,umfpack --star diagonal
run poisson-obtuse-galerkin poisson "$meshes/ball.mesh" --refine 2 --star galerkin --solver cholmod,cg
run poisson-scaled poisson --refine 2 --jitter 0.3 --scale 1e-6 --solver cholmod,cg --star diagonal
run poisson-translated poisson --refine 2 --jitter 0.3 --translate 1e8 --solver cholmod,cg --star diagonal
run poisson-unmoved poisson --refine 2 --jitter 0.3 --solver cholmod,cg --star diagonal
run poisson-needles poisson --refine 2 --stretch 1,1,1000 --solver cholmod,cg --star diagonal
run poisson-needles-jittered poisson --refine 2 --stretch 1,1,1000 --jitter 0.2 --solver cholmod,cg --star diagonal
run poisson-needles-jittered-galerkin poisson --refine 2 --stretch 1,1,1000 --jitter 0.2 --star galerkin --solver cholmod,cg

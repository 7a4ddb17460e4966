#!/usr/bin/env bash
# Runs the scenarios of docs/examples/singularities/ with the tool and plots each singularity,
# the non-redundant SC law against the pseudoinverse, into docs/figures/singularity_elbow.png
# and singularity_wrist.png (gnuplot). Usage: scripts/plot-singularity-examples.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
tool=${1:-build}/apps/spacedyn
runs=$(mktemp -d)
trap 'rm -rf "$runs"' EXIT
for s in elbow wrist; do
  for law in sc_adj pinv; do
    "$tool" teleop --scenario "docs/examples/singularities/${s}_${law}.json" --out "$runs/${s}_${law}.csv"
  done
done
# CSV columns: 1 t, 2-7 q1..q6, 8-13 dq1..dq6, 17 base_angle, 19 sigma_min, 23 travel,
# 24 path_deviation
plot() {  # name, singular joint column, its label, title
  local png="docs/figures/singularity_$1.png"
  gnuplot <<GNUPLOT
set terminal pngcairo size 1500,860 font ',11'
set output '$png.tmp'
set datafile separator ','
set key autotitle columnhead
m(a, b) = a > b ? a : b
qdmax(c) = m(m(m(abs(column(c)), abs(column(c+1))), m(abs(column(c+2)), abs(column(c+3)))), m(abs(column(c+4)), abs(column(c+5))))
set multiplot layout 2,3 title '$4'
set xlabel 't [s]'
set ylabel '$3 [rad]'
plot '$runs/$1_sc_adj.csv' using 1:$2 with lines lw 2 title 'sc\_adj', '$runs/$1_pinv.csv' using 1:$2 with lines lw 2 dt 2 title 'pinv'
set ylabel 'travel along the commanded line [m]'
plot '$runs/$1_sc_adj.csv' using 1:23 with lines lw 2 title 'sc\_adj', '$runs/$1_pinv.csv' using 1:23 with lines lw 2 dt 2 title 'pinv'
set ylabel 'base attitude change [rad]'
plot '$runs/$1_sc_adj.csv' using 1:17 with lines lw 2 title 'sc\_adj', '$runs/$1_pinv.csv' using 1:17 with lines lw 2 dt 2 title 'pinv'
set logscale y
set ylabel 'max_k |dq_k| [rad/s]'
plot '$runs/$1_sc_adj.csv' using 1:(qdmax(8)) with lines lw 2 title 'sc\_adj', '$runs/$1_pinv.csv' using 1:(qdmax(8)) with lines lw 2 dt 2 title 'pinv'
set ylabel 'sigma_{min}(J_{GJ})'
plot '$runs/$1_sc_adj.csv' using 1:19 with lines lw 2 title 'sc\_adj', '$runs/$1_pinv.csv' using 1:19 with lines lw 2 dt 2 title 'pinv'
set ylabel 'distance from the commanded line [m]'
plot '$runs/$1_sc_adj.csv' using 1:(m(column(24), 1e-17)) with lines lw 2 title 'sc\_adj', '$runs/$1_pinv.csv' using 1:(m(column(24), 1e-17)) with lines lw 2 dt 2 title 'pinv'
unset multiplot
GNUPLOT
  mv "$png.tmp" "$png"
  echo "wrote $png"
}
plot elbow 4 'elbow' 'Elbow (a fold of det J): sc\_adj passes it, the end point turning back on the line; pinv blows up'
plot wrist 6 'wrist\_2' 'Wrist: sc\_adj slows by the singular set, the wrist turns round it, and goes on along the line; pinv blows up'

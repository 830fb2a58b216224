#!/usr/bin/env bash
# Runs the truth matrix (../truth_matrix.yaml) sequence by sequence: each sequence cell, then its
# estimator cells, then frees the sequence's rendered depth (only the track cell reads it), and at
# the end collects the report. Cells that finished before are skipped, so an interrupted run
# goes on where it stopped.
#   scenarios/studies/truth_matrix/run_matrix.sh OUT [SPHEREBENCH]
set -euo pipefail
out=${1:?usage: run_matrix.sh OUT [path to spherebench]}
sb=${2:-spherebench}
here=$(cd "$(dirname "$0")" && pwd)
study="$here/../truth_matrix.yaml"
rigs=$(sed -n 's/^  - {name: \([A-Za-z0-9_-]*\), random:.*/\1/p' "$study")
scenarios=$(sed -n 's/^  - {name: \([A-Za-z0-9_-]*\), file: truth_matrix.*/\1/p' "$study")
variants="track hofa backend"
total=$(( $(echo "$rigs" | wc -w) * $(echo "$scenarios" | wc -w) ))
n=0
for scenario in $scenarios; do
  for rig in $rigs; do
    n=$((n + 1))
    echo "run_matrix: sequence $n/$total: $scenario with $rig" >&2
    for id in "sequence/$scenario/$rig/seed1" $(for v in $variants; do echo "vio/$v/$rig/$scenario/seed1"; done); do
      "$sb" study "$study" -o "$out" --quiet --cell "$id" >/dev/null || echo "run_matrix: $id failed (its cell.yaml says why)" >&2
    done
    rm -rf "$out/cells/sequence/$scenario/$rig/seed1/seq/mav0/"cam*/depth
  done
done
"$sb" study --collect "$out"

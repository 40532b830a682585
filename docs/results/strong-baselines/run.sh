#!/usr/bin/env bash
# The strong-baselines study (issue 14): 3 arms × scenarios 1 and 2 × the paper's protocol and
# equal evaluations, each study's report, and one comparison per protocol. Resumable: run it
# again after an interruption. Usage: run.sh [OUT] (default: strong-baselines-runs); WORKERS
# sets the worker processes (default 1).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
out="${1:-strong-baselines-runs}"
start=$(date +%s)
for spec in "$here"/specs/*.toml; do
    name="$(basename "$spec" .toml)"
    eosma bench run "$spec" --out "$out/$name" --workers "${WORKERS:-1}" --quiet
    eosma bench report "$out/$name"
done
paper=() equal=()
for k in 1 2; do
    for arm in paper7dof panda iiwa14; do
        paper+=("$out/s$k-$arm")
        equal+=("$out/s$k-$arm-nfev")
    done
done
eosma bench compare "${paper[@]}" --out "$out/compare-paper-protocol"
eosma bench compare "${equal[@]}" --out "$out/compare-equal-nfev"
echo "wall time: $(( $(date +%s) - start )) s"

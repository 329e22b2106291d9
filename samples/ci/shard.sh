#!/usr/bin/env bash
# One CI job's share of the work: shard I of N of the shader check and of a render.
#   samples/ci/shard.sh I N OUTDIR      (from the repository root; DXR_RUN names the binary)
# The GitHub Actions, Slurm and Kubernetes examples beside this file run it once per index;
# merge.sh then joins what the N jobs wrote. Exits 1 when the check found errors, after the
# render, so the reports are written either way.
set -euo pipefail
i=$1
n=$2
out=$3
dxr=${DXR_RUN:-dxr-run}
mkdir -p "$out"
status=0
"$dxr" check --manifest samples/ci/dxr-check.toml --shard "$i/$n" \
    --diagnostics-format sarif > "$out/check-$i.sarif" || status=$?
"$dxr" render samples/mirror --shard "$i/$n" -o "$out/mirror-$i.dxrs" --quiet
exit "$status"

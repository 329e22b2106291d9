#!/usr/bin/env bash
# After every shard.sh job: one SARIF report (for code scanning) and the whole image.
#   samples/ci/merge.sh OUTDIR          (from the repository root; DXR_RUN names the binary)
set -euo pipefail
out=$1
dxr=${DXR_RUN:-dxr-run}
"$dxr" merge-reports "$out"/check-*.sarif -o "$out/check.sarif"
"$dxr" merge "$out"/mirror-*.dxrs -o "$out/mirror.png"

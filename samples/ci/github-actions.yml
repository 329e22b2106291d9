# A GitHub Actions workflow (copy to .github/workflows/): four jobs each check a quarter of the
# shader tree and render a quarter of the image; a last job merges the SARIF reports, uploads
# them to code scanning, and assembles the image.
name: shaders
on: [push, pull_request]

jobs:
  shard:
    runs-on: ubuntu-latest
    strategy:
      fail-fast: false
      matrix:
        shard: [1, 2, 3, 4]
    steps:
      - uses: actions/checkout@v4
      - run: cargo install --locked --path tools/dxr-run
      # Writes out/check-N.sarif and out/mirror-N.dxrs; fails on check errors after writing.
      - run: samples/ci/shard.sh ${{ matrix.shard }} 4 out
      - uses: actions/upload-artifact@v4
        if: always()
        with:
          name: shard-${{ matrix.shard }}
          path: out/

  merge:
    needs: shard
    if: always()
    runs-on: ubuntu-latest
    permissions:
      security-events: write
    steps:
      - uses: actions/checkout@v4
      - run: cargo install --locked --path tools/dxr-run
      - uses: actions/download-artifact@v4
        with:
          pattern: shard-*
          path: out/
          merge-multiple: true
      - run: samples/ci/merge.sh out
      - uses: github/codeql-action/upload-sarif@v3
        with:
          sarif_file: out/check.sarif
      - uses: actions/upload-artifact@v4
        with:
          name: mirror
          path: out/mirror.png

#!/usr/bin/env bash
# Seeds for the scene_file target: the project's scene files, each prefixed with the byte that
# picks its format (0 obj, 1 ply, 2 gltf, 3 glb), plus an ASCII and a binary PLY quad.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=tools/fuzz/corpus/scene_file
mkdir -p "$out"
for f in hlsl-tests/run/scenes/*.obj hlsl-tests/run/scenes/*.gltf; do
    case "$f" in *.obj) k='\x00' ;; *.gltf) k='\x02' ;; esac
    { printf "$k"; cat "$f"; } > "$out/$(basename "$f")"
done
ply_header() {
    printf 'ply\nformat %s 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n' "$1"
}
{ printf '\x01'; ply_header ascii; printf '0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n'; } > "$out/quad-ascii.ply"
{ printf '\x01'; ply_header binary_little_endian
  python3 -c 'import struct,sys; sys.stdout.buffer.write(struct.pack("<12f", 0,0,0, 1,0,0, 1,1,0, 0,1,0) + bytes([4]) + struct.pack("<4i", 0,1,2,3))'
} > "$out/quad-binary.ply"

//@ test: run
//@ dispatch: 16x12x1
//@ buffer: Lit = 192
//@ expect-packet-rays: 28
// Packet lanes run past their reach over threads that trace nothing (packets-run-ahead.hlsl
// with 8 more such blocks): the 20 blocks (4 × 2 pixels) of rows 0 to 9 trace no ray (5), more
// blocks than a lane may start past the oldest unfinished one (16, raised 8 at a time), so the
// lanes wait for blocks before any ray is traced; the 4 blocks of rows 10 and 11 trace a ray
// each, whose closest-hit shader traces a shadow ray (0 or 1; 7 on a miss). Rays go along +z
// from z = 3 at x = -1.35 + 0.3·x at a floor quad (z = 5, x and y in [-1, 1]); a blocker quad
// at z = 2 over x < 0 shadows the floor's left half. The structure's box spans x from -2 to 1:
// 16 primary rays enter it and the 12 shadow rays of the hits, 28, each walked by the packet
// path.
/*@run
[pipeline]
hit_groups = [{ closest_hit = "CH" }]
miss = ["Miss", "ShadowMiss"]
max_recursion_depth = 2
[[scene.blas]]
name = "both"
[[scene.blas.geometry]]
positions = [[-1.0, -1.0, 5.0], [-1.0, 1.0, 5.0], [1.0, 1.0, 5.0], [1.0, -1.0, 5.0],
             [-2.0, -2.0, 2.0], [-2.0, 2.0, 2.0], [0.0, 2.0, 2.0], [0.0, -2.0, 2.0]]
indices = [[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]]
[[scene.instance]]
blas = "both"
*/
#define TRACED_ROW 10
#include "include/packets-run-ahead.hlsli"
//@ expect-buffer: Lit = 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 7 7 0 0 0 1 1 1 7 7 7 7 7 7 7 7 7 7 0 0 0 1 1 1 7 7 7 7 7 7 7 7

//@ test: run
//@ dispatch: 4
//@ buffer: Out = 4
// `static const` tables whose initializers compute constants (literals, arithmetic, math,
// other constant tables) live in the library's constant block, computed once at compile time
// (the IR shows them as `constant`, hlsl-tests/ir/static-const-tables.hlsl): a lookup table
// costs nothing per invocation. One whose initializer reads a constant-buffer value or a
// system value is computed per invocation, as HLSL evaluates it (kScaled, kLane), and a
// mutable `static` table stays private to each invocation (kScratch).
/*@run
[cbuffer]
scale = 3
*/
RWStructuredBuffer<float> Out;
float scale;
static const float kSquares[8] = { 0, 1, 4, 9, 16, 25, 36, 49 };
static const float kRoots[4] = { sqrt(kSquares[0]), sqrt(kSquares[1]), sqrt(kSquares[4]), sqrt(kSquares[7]) };
static const float kScaled[2] = { scale, 2 * scale };
static const uint kLane[1] = { DispatchRaysIndex().x };
static float kScratch[4] = { 1, 1, 1, 1 };

[shader("raygeneration")]
void RG() {
    uint i = DispatchRaysIndex().x;
    kScratch[i] += 10;          // each invocation changes its own copy only
    Out[i] = kSquares[i * 2] + kRoots[i] * 100 + kScaled[i & 1] * 1000 + kLane[0] * 10000
           + kScratch[i] + kScratch[(i + 1) & 3];
}
// i = 0: 0 + 0 + 3000 + 0 + 11 + 1;  1: 4 + 100 + 6000 + 10000 + 12;
// 2: 16 + 400 + 3000 + 20000 + 12;   3: 36 + 700 + 6000 + 30000 + 12
//@ expect-buffer: Out = 3012 16116 23428 36748

//@ test: run
//@ dispatch: 4x1x1
// InterlockedMax/Min on an int RWTexture2D texel: 16 threads write linear − 8; the texel at
// (0, 0) keeps the maximum 7, the one at (1, 0) the minimum −8 (it starts at 0).
/*@run
[output]
texture = "Peak"
*/
RWTexture2D<int> Peak;

[numthreads(4, 1, 1)]
void CS(uint3 id : SV_DispatchThreadID) {
    InterlockedMax(Peak[uint2(0, 0)], (int)id.x - 8);
    InterlockedMin(Peak[uint2(1, 0)], (int)id.x - 8);
}
//@ expect-pixel: 0 0 = 7
//@ expect-pixel: 1 0 = -8

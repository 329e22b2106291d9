//@ test: run
//@ dispatch: 2
//@ buffer: Out = 2
//@ buffer: Sums = 4
// 64-bit members in structured buffers and constant buffers, with DXC's layouts: in a buffer
// element a 64-bit member aligns to 8 bytes and the struct's size rounds up to 8 (Item: a at
// 0, b at 8, c at 16, d at 24, 32 bytes a stride); in a cbuffer a double aligns to 8 within its
// 16-byte register and a double3 starts a register (x at 0, y at 8, z at 16–40, w at 40). Run
// files give one number per value (padding takes none); dumps read them back the same way.
/*@run
[buffers.Items]
data = [1.5, 0.1, 5000000000, 7,   -2.0, 1e300, -1, 8]   # -1: all ones (TOML integers are i64)
[buffers.Raw]
data = [0, 0, 1, 2]
[cbuffer]
x = 0.25
y = 0.3
z = [1.0, 2.0, 4294967296.5]
w = 3.0
*/
struct Item { float a; double b; uint64_t c; uint d; };
StructuredBuffer<Item> Items;
RWStructuredBuffer<Item> Out;
RWStructuredBuffer<double> Sums;
ByteAddressBuffer Raw;
cbuffer Constants { float x; double y; double3 z; float w; };

[numthreads(2, 1, 1)]
void CS(uint3 id : SV_DispatchThreadID) {
    Item it = Items[id.x];
    it.a += 1;
    it.b *= 2;
    it.c += 1;                         // 5000000001; uint64 max wraps to 0
    it.d += id.x;
    Out[id.x] = it;
    if (id.x == 0) {
        Sums[0] = y * 10;              // 3 (the double 0.3, not the float)
        Sums[1] = z.z - 4294967296;    // 0.5: z.z is a double
        Sums[2] = x + w;               // 3.25
        uint64_t r = Raw.Load<uint64_t>(8);
        Sums[3] = (double)r;           // 1 + 2·2^32
    }
}
//@ expect-buffer: Out = 2.5 0.2 5000000001 7  -1 2e300 0 9
//@ expect-buffer: Sums = 3 0.5 3.25 8589934593

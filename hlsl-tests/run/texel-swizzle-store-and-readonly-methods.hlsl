//@ test: run
//@ dispatch: 1
//@ buffer: Out = 10
// Components of a writable texel are a place (`Out[p].rgb += c`, a write mask through a
// swizzle), and a method called on an element of a read-only StructuredBuffer runs on a copy.
/*@run
[buffers.Items]
data = [1, 2, 3, 4]
*/
struct Item {
    float2 a;
    float2 b;
    float Sum() { return a.x + a.y + b.x + b.y; }
    float Bump() { a.x += 100; return a.x; }
};

RWTexture2D<float4> Image;
StructuredBuffer<Item> Items;
RWStructuredBuffer<float> Out;

[shader("raygeneration")]
void RG() {
    Image[uint2(0, 0)] = float4(1, 1, 1, 1);
    Image[uint2(0, 0)].rgb += float3(1, 2, 3);
    float4 t1 = Image[uint2(0, 0)];
    Image[uint2(0, 0)].wx = float2(10, 20);
    Out[0] = Items[0].Sum();
    // What the method writes goes to the copy: the buffer keeps its element.
    Out[1] = Items[0].Bump() + Items[0].a.x;
    float4 t0 = Image[uint2(0, 0)];
    Out[2] = t0.x; Out[3] = t0.y; Out[4] = t0.z; Out[5] = t0.w;
    Out[6] = t1.x; Out[7] = t1.y; Out[8] = t1.z; Out[9] = t1.w;
}
//@ expect-buffer: Out = 10 102 20 3 4 10 2 3 4 1

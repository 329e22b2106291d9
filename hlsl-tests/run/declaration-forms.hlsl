//@ test: run
//@ dispatch: 1
//@ buffer: Out = 3
// Declaration forms from real shaders: `unorm`/`snorm` texel qualifiers (texels are 32-bit
// floats here, so they only parse), `const` locals sizing arrays, bare `matrix`/`vector`
// (float4x4/float4), several declarators in a `for` header, vector initializer lists, empty
// statements and literal swizzles.
RWStructuredBuffer<float> Out;
RWTexture2D<unorm float4> Color;

[numthreads(1, 1, 1)]
void CS() {
    float sum = 0;
    for (int i = 0, j = 10; i < 2; i++, j--) { sum += j; }
    Out[0] = sum;                                // 10 + 9
    const uint N = 4;
    float arr[N * 2];
    arr[7] = 3;
    matrix m = (matrix)1;
    vector v = (vector)2;
    float2 f = { 1, 2 };
    if (f.x > 0) ; else ;
    float4 c = float4(0.5.xxx, 1);
    Out[1] = arr[7] + m[3][3] + v.w + f.y + c.x;   // 3 + 1 + 2 + 2 + 0.5
    Color[uint2(0, 0)] = float4(0.25, 0.5, 0.75, 1);
    Out[2] = Color[uint2(0, 0)].z;                 // 0.75
}
//@ expect-buffer: Out = 19 8.5 0.75

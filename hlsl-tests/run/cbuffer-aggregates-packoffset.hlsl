//@ test: run
//@ dispatch: 1
//@ buffer: Out = 12
// Constant buffers with arrays, structs and matrices (fact sheet §9.1 packing: every array
// element and every struct starts a 16-byte register; a following member may share the last
// one), `packoffset`, and fields set from the run file by their element names
// (`lights[1].color`). Matrices are set row by row and stored column_major.
/*@run
[cbuffer]
"lights[0].color" = [1.0, 0.0, 0.0]
"lights[0].power" = 2.0
"lights[1].color" = [0.0, 1.0, 0.0]
"lights[1].power" = 3.0
"weights[0]" = 0.5
"weights[2]" = 0.25
count = 7
xf = [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]
late = 9.5
early = [1.0, 2.0]
*/
struct Light { float3 color; float power; };
cbuffer Scene : register(b0) {
    Light lights[2];    // c0, c1
    float weights[3];   // c2.x, c3.x, c4.x
    uint count;         // c4.y: shares the array's last register
    float2x3 xf;        // column_major: three registers c5..c7 of two floats
};
cbuffer Packed : register(b1) {
    float late : packoffset(c2.z);
    float2 early : packoffset(c0);
};
RWStructuredBuffer<float> Out;

float Sum(float w[3]) { return w[0] + w[1] + w[2]; }

[numthreads(1, 1, 1)]
void CS(uint3 id : SV_DispatchThreadID) {
    uint i = id.x + 1;
    Light l = lights[i];                 // dynamic index into the array
    Out[0] = l.color.y + l.power;
    Out[1] = lights[0].color.x * lights[0].power;
    Out[2] = Sum(weights);               // an array from the constant buffer as an argument
    Out[3] = count;
    Out[4] = xf._m01;
    Out[5] = xf[1].z;
    float2 v = mul(xf, float3(1, 1, 1)); // (6, 15)
    Out[6] = v.x;
    Out[7] = v.y;
    Out[8] = late;
    Out[9] = early.y;
    Out[10] = weights[1];
    Out[11] = lights[i].power * 10;
}
//@ expect-buffer: Out = 4 2 0.75 7 2 6 6 15 9.5 2 0 30

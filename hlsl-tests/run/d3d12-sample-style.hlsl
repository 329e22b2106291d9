//@ test: run
//@ size: 1x1
// The shape of the Microsoft D3D12 raytracing samples: a ConstantBuffer<T>, 16-bit indices read
// from a ByteAddressBuffer (their Load3x16BitIndices), vertex attributes from a
// StructuredBuffer, interpolated with the barycentrics through an array parameter, `(T)0`,
// `typedef`'d attributes, `inline`, `~0` masks, and `static` globals private to the invocation.
/*@run
[cbuffer]
"g_sceneCB.rayOrigin" = [0.25, 0.25, -3.0]
[buffers.Indices]
# The embedded octahedron's 24 indices, two 16-bit indices per word.
data = [262146, 131072, 262145, 327682, 131073, 327680, 3, 196612, 65540, 65539, 196613, 5]
[buffers.Vertices]
# position, colour = (i, 10 i, 100 i) for vertex i
data = [0,0,0, 0,0,0,  0,0,0, 1,10,100,  0,0,0, 2,20,200,  0,0,0, 3,30,300,  0,0,0, 4,40,400,  0,0,0, 5,50,500]
*/
struct SceneConstantBuffer { float3 rayOrigin; float pad; };
struct Vertex { float3 position; float3 color; };
struct RayPayload { float4 color; };
typedef BuiltInTriangleIntersectionAttributes MyAttributes;

RaytracingAccelerationStructure Scene : register(t0, space0);
RWTexture2D<float4> RenderTarget : register(u0);
ByteAddressBuffer Indices : register(t1, space0);
StructuredBuffer<Vertex> Vertices : register(t2, space0);
ConstantBuffer<SceneConstantBuffer> g_sceneCB : register(b0);

static uint s_calls;

uint3 Load3x16BitIndices(uint offsetBytes) {
    uint3 indices;
    const uint dwordAlignedOffset = offsetBytes & ~3;
    const uint2 four16BitIndices = Indices.Load2(dwordAlignedOffset);
    if (dwordAlignedOffset == offsetBytes) {
        indices.x = four16BitIndices.x & 0xffff;
        indices.y = (four16BitIndices.x >> 16) & 0xffff;
        indices.z = four16BitIndices.y & 0xffff;
    } else {
        indices.x = (four16BitIndices.x >> 16) & 0xffff;
        indices.y = four16BitIndices.y & 0xffff;
        indices.z = (four16BitIndices.y >> 16) & 0xffff;
    }
    return indices;
}

float3 HitAttribute(float3 vertexAttribute[3], MyAttributes attr) {
    return vertexAttribute[0] +
        attr.barycentrics.x * (vertexAttribute[1] - vertexAttribute[0]) +
        attr.barycentrics.y * (vertexAttribute[2] - vertexAttribute[0]);
}

inline void bump() { s_calls++; }

[shader("raygeneration")]
void MyRaygenShader() {
    bump();
    bump();
    RayDesc ray;
    ray.Origin = g_sceneCB.rayOrigin;
    ray.Direction = float3(0, 0, 1);
    ray.TMin = 0.001;
    ray.TMax = 10000.0;
    RayPayload payload = (RayPayload)0;
    TraceRay(Scene, RAY_FLAG_CULL_BACK_FACING_TRIANGLES, ~0, 0, 1, 0, ray, payload);
    RenderTarget[DispatchRaysIndex().xy] = float4(payload.color.xyz, s_calls);
}

[shader("closesthit")]
void MyClosestHitShader(inout RayPayload payload, in MyAttributes attr) {
    uint indexSizeInBytes = 2;
    uint indicesPerTriangle = 3;
    uint triangleIndexStride = indicesPerTriangle * indexSizeInBytes;
    uint baseIndex = PrimitiveIndex() * triangleIndexStride;
    const uint3 indices = Load3x16BitIndices(baseIndex);
    float3 vertexColors[3] = {
        Vertices[indices[0]].color,
        Vertices[indices[1]].color,
        Vertices[indices[2]].color
    };
    payload.color = float4(HitAttribute(vertexColors, attr), 1);
}

[shader("miss")]
void MyMissShader(inout RayPayload payload) {
    payload.color = float4(0, 0, 0, 1);
}
//@ expect-pixel: 0 0 = 3 30 300 2 ~1e-4

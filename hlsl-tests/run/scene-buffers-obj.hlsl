//@ test: run
//@ size: 2x1
// Scene buffers from an OBJ file with its .mtl: texture coordinates, normals, and one material
// per `usemtl` (material 0 is the default; the file's follow in order). Pixel 0 hits the Red
// triangle at (0.25, 0.75), pixel 1 the Blue one at (0.75, 0.25). Red: Kd (1, 0, 0), Ke z 0.5,
// Ns 98 → roughness sqrt(2 / 100); Blue: Kd (0, 0, 1), d 0.5.
/*@run
[scene]
file = "scenes/two-materials.obj"
[buffers.Indices]
scene = "indices"
[buffers.Normals]
scene = "normals"
[buffers.UVs]
scene = "uvs"
[buffers.TriangleMaterials]
scene = "triangle_materials"
[buffers.Materials]
scene = "materials"
[buffers.Out]
count = 4
*/
struct Material { float4 baseColor; float4 emissive; float metallic; float roughness; float alphaCutoff; uint doubleSided; };
RaytracingAccelerationStructure scene;
RWTexture2D<float4> outTex;
StructuredBuffer<uint3> Indices;
StructuredBuffer<float3> Normals;
StructuredBuffer<float2> UVs;
StructuredBuffer<uint> TriangleMaterials;
StructuredBuffer<Material> Materials;
RWStructuredBuffer<float4> Out;
struct P { float t; };

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    RayDesc r = { float3(0.25 + 0.5 * x, 0.75 - 0.5 * x, 0), 0.0, float3(0, 0, 1), 100.0 };
    P p = { -1 };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 0, 0, r, p);
    outTex[DispatchRaysIndex().xy] = float4(p.t, 0, 0, 1);
}

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) {
    uint3 i = Indices[PrimitiveIndex()];
    float3 w = float3(1 - a.barycentrics.x - a.barycentrics.y, a.barycentrics.x, a.barycentrics.y);
    float2 uv = w.x * UVs[i.x] + w.y * UVs[i.y] + w.z * UVs[i.z];
    uint mi = TriangleMaterials[PrimitiveIndex()];
    Material m = Materials[mi];
    uint o = 2 * PrimitiveIndex();
    Out[o] = float4(uv, Normals[i.y].z, mi);
    Out[o + 1] = float4(m.baseColor.rba, m.emissive.z + 10 * m.roughness);
    p.t = RayTCurrent();
}

[shader("miss")]
void Miss(inout P p) { p.t = 0; }
//@ expect-pixel: 0 0 = 4 0 0 1
//@ expect-pixel: 1 0 = 4 0 0 1
//@ expect-buffer: Out = 0.25 0.75 -1 1   1 0 1 1.914214
//@ expect-buffer: Out = 0.75 0.25 -1 2   0 1 0.5 10 ~1e-5

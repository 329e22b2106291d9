//@ test: run
//@ size: 2x1
// Scene buffers from a glTF file (spec/run-files.md, "Scene buffers"): one mesh with two
// primitives (geometries 0 and 1), instanced by two nodes. A hit shader finds its geometry as
// Geometries[InstanceGeometry[InstanceIndex()] + GeometryIndex()], its triangle through the
// record's first triangle, and interpolates the vertex attributes with the barycentrics.
// Pixel 0 hits primitive 0 of node 0 (t = 5, barycentrics (0.2, 0.2), material 0: red,
// metallic 0.25, roughness 0.5, emissive z 0.75, MASK cutoff 0.3, double-sided); pixel 1 hits
// primitive 1 of node 1 (non-indexed, no material: the default one after the document's).
/*@run
[scene]
file = "scenes/attributes-materials.gltf"
[buffers.Geometries]
scene = "geometries"
[buffers.InstanceGeometry]
scene = "instance_geometry"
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
count = 6
*/
struct Material { float4 baseColor; float4 emissive; float metallic; float roughness; float alphaCutoff; uint doubleSided; };
RaytracingAccelerationStructure scene;
RWTexture2D<float4> outTex;
StructuredBuffer<uint4> Geometries;
StructuredBuffer<uint> InstanceGeometry;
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
    RayDesc r = { float3(0.2 + 12 * x, 0.2, 0), 0.0, float3(0, 0, 1), 100.0 };
    P p = { -1 };
    TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 0, 0, r, p);   // one hit group for every geometry
    outTex[DispatchRaysIndex().xy] = float4(p.t, 0, 0, 1);
}

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) {
    uint4 g = Geometries[InstanceGeometry[InstanceIndex()] + GeometryIndex()];
    uint tri = g.x + PrimitiveIndex();
    uint3 i = Indices[tri];
    float3 w = float3(1 - a.barycentrics.x - a.barycentrics.y, a.barycentrics.x, a.barycentrics.y);
    float2 uv = w.x * UVs[i.x] + w.y * UVs[i.y] + w.z * UVs[i.z];
    float3 n = Normals[i.x];
    Material m = Materials[TriangleMaterials[tri]];
    uint o = 3 * InstanceIndex();
    Out[o] = float4(uv, n.x, n.z);
    Out[o + 1] = float4(m.baseColor.rgb, m.metallic);
    Out[o + 2] = float4(m.emissive.z, m.roughness, m.alphaCutoff, g.x + 10 * m.doubleSided);
    p.t = RayTCurrent();
}

[shader("miss")]
void Miss(inout P p) { p.t = 0; }
//@ expect-pixel: 0 0 = 5 0 0 1
//@ expect-pixel: 1 0 = 7 0 0 1
//@ expect-buffer: Out = 0.2 0.2 0 -1   1 0 0 0.25   0.75 0.5 0.3 10
//@ expect-buffer: Out = 0.6 0.6 1 0    1 1 1 0      0 1 -1 1 ~1e-6

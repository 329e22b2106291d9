//@ test: check
// Generated from spec/stages.md: `DispatchRaysIndex` is not available in compute shaders.
RaytracingAccelerationStructure scene;
groupshared uint gs;
struct P { float4 c; };
struct A { float2 b; };

[shader("compute")]
[numthreads(1, 1, 1)]
void Entry() {
    P q = (P)0;
    uint3 v = DispatchRaysIndex();
//            ^^^^^^^^^^^^^^^^^ error[E0400]: `DispatchRaysIndex` is not available in compute: Entry → DispatchRaysIndex
//            = `DispatchRaysIndex` is available in: raygeneration, intersection, anyhit, closesthit, miss, callable
}

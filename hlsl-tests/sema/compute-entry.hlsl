//@ test: check
// Compute entry rules: a thread-group size within D3D12's limits, parameters that carry compute
// system values with their types, `numthreads` only on compute shaders, and no thread-group
// memory or barriers (not simulated yet).
RWStructuredBuffer<uint> Out;

[shader("compute")]
void NoSize(uint3 id : SV_DispatchThreadID) {
//   ^^^^^^ error[E0308]: a compute shader needs `[numthreads(x, y, z)]`
    Out[0] = id.x;
}

[numthreads(2048, 1, 1)]
//^^^^^^^^^^^^^^^^^^^^^^^^ error[E0308]: numthreads(2048, 1, 1) is outside D3D12's limits
//= each size is at least 1, x and y at most 1024, z at most 64, and x·y·z at most 1024
void TooWide(uint3 id : SV_DispatchThreadID) {
    Out[0] = id.x;
}

[numthreads(8, 8, 1)]
void BadInputs(float3 pos : SV_DispatchThreadID, uint3 gi : SV_GroupIndex, uint k, uint3 t : SV_Position) {
//             ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0309]: `SV_DispatchThreadID` is `uint`, `uint2` or `uint3` (an `in` parameter)
//                                               ^^^^^^^^^^^^^^^^^^^^^^^^ error[E0309]: `SV_GroupIndex` is `uint` (an `in` parameter)
//                                                                         ^^^^^^ error[E0309]: compute shader parameter `k` needs a compute system-value semantic
//                                                                         = the compute inputs are: SV_DispatchThreadID, SV_GroupID, SV_GroupThreadID, SV_GroupIndex
//                                                                                           ^^^^^^^^^^^ error[E0309]: compute shader parameter `t` needs a compute system-value semantic
//                                                                                           = the compute inputs are: SV_DispatchThreadID, SV_GroupID, SV_GroupThreadID, SV_GroupIndex
    Out[0] = k;
}

[shader("raygeneration")]
[numthreads(1, 1, 1)]
//^^^^^^^^^^^^^^^^^^^^^ error[E0308]: `numthreads` applies to compute shaders, not to a raygeneration shader
void RG() {
    Out[0] = DispatchRaysIndex().x;
}

groupshared float tile[64];

[numthreads(64, 1, 1)]
void Shared(uint i : SV_GroupIndex) {
    tile[i] = i;
    GroupMemoryBarrierWithGroupSync();
    Out[i] = (uint)tile[63 - i];
}

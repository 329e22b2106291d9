//@ test: check
// groupshared memory and barriers belong to compute shaders: reached from a ray-tracing entry
// they are stage errors with the call chain. groupshared holds numbers only, at most 32 KiB
// per group (counter and big take 32756 bytes: they fit); an initializer is ignored (as in DXC);
// atomics need groupshared or UAV memory.
RWStructuredBuffer<uint> Out;
groupshared uint counter;
groupshared float4 big[2047];
groupshared float overflow[8];
//                ^^^^^^^^^^^ error[E0250]: `groupshared` memory would take 32788 bytes; D3D12 allows 32768 per thread group
groupshared Texture2D tex;
//                    ^^^ error[E0250]: `groupshared` variables hold numbers: `tex` is a `Texture2D<float4>`
groupshared uint seeded = 7;
//                        ^ warning[W0005]: the initializer of a `groupshared` variable is ignored
static uint privateCount;

void Bump() {
    InterlockedAdd(counter, 1);
//                 ^^^^^^^ error[E0400]: `groupshared` is not available in raygeneration: RG → Bump → groupshared
//  = `groupshared` is available in: compute
    GroupMemoryBarrierWithGroupSync();
//  ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0400]: `GroupMemoryBarrierWithGroupSync` is not available in raygeneration: RG → Bump → GroupMemoryBarrierWithGroupSync
//  = `GroupMemoryBarrierWithGroupSync` is available in: compute
}

[shader("raygeneration")]
void RG() {
    Bump();
}

[numthreads(64, 1, 1)]
void CS(uint gi : SV_GroupIndex) {
    Bump();
    big[gi] = gi;
    InterlockedAdd(privateCount, 1);
//                 ^^^^^^^^^^^^ error[E0235]: `InterlockedAdd` needs a `uint` or `int` in a RW buffer, an integer RW texture or `groupshared` memory
    Out[gi] = counter + seeded + (uint)big[63 - gi].x;
}

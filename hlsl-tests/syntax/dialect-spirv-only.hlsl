//@ test: check
// DXC's SPIR-V-only extensions outside `#ifdef __spirv__` (raw buffer pointers, inline SPIR-V)
// are named as such; inside it they are compiled out as DXC does for DXIL.
#ifdef __spirv__
[[vk::ext_instruction(4)]] float Hidden(float x);
#endif
RWStructuredBuffer<float> Out;
cbuffer C { uint64_t address; };

[numthreads(1, 1, 1)]
void CS() {
    Out[0] = vk::RawBufferLoad<float>(address);
//           ^^^^^^^^^^^^^^^^^ error[E0003]: `vk::RawBufferLoad` is not HLSL that DXC compiles to DXIL
//           = HLSL for SPIR-V only (`dxc -spirv`): DXIL and ray tracing on D3D12 have no such construct
}

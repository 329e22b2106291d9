//@ test: check
// D3D12's size limits: a structured buffer's element is at most 2048 bytes and a constant
// buffer at most 64 KiB. Both also bound what a read through an unbound (null) descriptor may
// touch: the runtime's zero page behind it is 64 KiB + 256 bytes.
struct Big { float4 rows[129]; };
    StructuredBuffer<Big> tooBig;
//  ^^^^^^^^^^^^^^^^^^^^^ error[E0255]: `Big` elements are 2064 bytes; a structured buffer's stride is at most 2048
struct Fits { float4 rows[128]; };
RWStructuredBuffer<Fits> fits;

cbuffer Huge {
    float4 first;
    float4 table[4096];
//  ^^^^^^ error[E0256]: constant buffer `Huge` is 65552 bytes; a constant buffer holds at most 65536 (4096 registers of 16 bytes)
};

[numthreads(1, 1, 1)]
void main() {
    fits[0].rows[0] = first + table[0];
}

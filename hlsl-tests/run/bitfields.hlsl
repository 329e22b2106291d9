//@ test: run
//@ dispatch: 1
//@ buffer: Out = 10
//@ buffer: Raw = 1
// HLSL 2021 bitfields: consecutive fields of one type share a 32-bit word from its low bits
// (C's packing), a field that does not fit starts the next word, `int` fields sign-extend,
// writes keep the neighbours' bits and truncate to the width; compound assignment and ++ work
// on them, methods see them unqualified, and in a buffer they are the packed words DXC writes.
struct Packed {
    uint kind : 4;
    uint index : 20;
    uint flags : 8;
    int delta : 6;
    int rest : 26;
    float weight;
    uint Mixed() { return kind * 1000 + flags; }
};
RWStructuredBuffer<int> Out;
RWStructuredBuffer<Packed> Raw;

[numthreads(1, 1, 1)]
void CS() {
    Packed p = (Packed)0;
    p.kind = 9;
    p.index = 123456;
    p.flags = 0x1FF;     // 9 bits into 8: 0xFF
    p.delta = -5;
    p.rest = 1000;
    p.weight = 0.5;
    p.kind += 3;         // 12
    p.index++;           // 123457
    Out[0] = p.kind;
    Out[1] = p.index;
    Out[2] = p.flags;
    Out[3] = p.delta;
    Out[4] = p.rest;
    Out[5] = p.Mixed();
    p.delta = 31;        // the largest 6-bit int
    Out[6] = p.delta;
    p.delta = 32;        // wraps to -32
    Out[7] = p.delta;
    Out[8] = sizeof(Packed);
    Raw[0] = p;
    Out[9] = Raw[0].index;
}
// word 0 = 12 | 123457 << 4 | 0xFF << 24 = 4280165404; word 1 = -32 & 63 = 32
// | 1000 << 6 = 64032; word 2 = 0.5
//@ expect-buffer: Out = 12 123457 255 -5 1000 12255 31 -32 12 123457
//@ expect-buffer: Raw = 4280165404 64032 0.5

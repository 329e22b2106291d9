//@ test: run
//@ dispatch: 1
//@ buffer: Out = 8
// Bit intrinsics and dot on 64-bit operands: countbits, firstbithigh (signed: the first bit
// that differs from the sign) and firstbitlow give uint positions over 64 bits (0xFFFFFFFF when
// no bit is set); reversebits keeps the 64-bit width; dot sums double products in order.
RWStructuredBuffer<uint> Out;
[numthreads(1, 1, 1)]
void CS() {
    uint64_t a = 0xF000000000000001ul;
    Out[0] = countbits(a);                 // 5
    Out[1] = firstbithigh(a);              // 63
    Out[2] = firstbitlow(a << 4);          // 4
    int64_t n = -2;
    Out[3] = firstbithigh(n);              // ~n = 1 → 0
    Out[4] = (uint)(reversebits(1ul) >> 32);   // 0x80000000
    double3 d = double3(1, 2, 3);
    Out[5] = (uint)dot(d, d);              // 14
    uint64_t2 v = uint64_t2(3, 0);
    uint2 c = countbits(v);
    Out[6] = c.x * 10 + (firstbitlow(v).y == 0xFFFFFFFF ? 1 : 0);  // 21
    Out[7] = firstbithigh(0ul);            // 0xFFFFFFFF
}
//@ expect-buffer: Out = 5 63 4 0 2147483648 14 21 4294967295

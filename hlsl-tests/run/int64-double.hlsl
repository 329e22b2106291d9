//@ test: run
//@ dispatch: 1x1x1
// 64-bit scalars: int64_t, uint64_t and double in locals, arrays, structs, parameters and
// returns, with C's conversion rules, DXC's literal rules and the fact sheet's §9.3/§9.4
// semantics (masked shift counts, truncating division, no trap on division by zero,
// saturating float→int, round-toward-zero double→float). Each slot's expectation is derived in
// its comment.
RWStructuredBuffer<uint> Out;

// FNV-1a over one byte: a 64-bit value through a parameter and a return.
uint64_t Fnv1a(uint64_t h, uint b) {
    h ^= b;
    return h * 0x100000001b3;
}

struct Sample { double weight; int count; };

[numthreads(1, 1, 1)]
void CS(uint3 id : SV_DispatchThreadID) {
    uint zero = id.x;
    // 0, 1: uint64_t + int stays 64-bit: 2^32.
    uint64_t a = 0xFFFFFFFFu;
    a = a + 1;
    Out[0] = (uint)a;            // 0
    Out[1] = (uint)(a >> 32);    // 1
    // 2, 3: an `ul` literal times 16 = 0x12_3456_7890.
    uint64_t m = 0x123456789ul * 16;
    Out[2] = (uint)m;            // 0x34567890 = 878082192
    Out[3] = (uint)(m >> 32);    // 0x12 = 18
    // 4: 5000000000 does not fit in 32 bits, so it is an int64_t literal.
    Out[4] = (uint)(5000000000 / 1000);   // 5000000
    // 5: shift counts are masked to 63: 1 << 64 is 1 << 0.
    uint64_t one = 1;
    Out[5] = (uint)((one << 63) >> 32) + (uint)(one << (zero + 64));   // 0x80000000 + 1
    // 6, 7: signed division truncates toward zero, % takes the dividend's sign.
    int64_t n = -7;
    Out[6] = (uint)(int)(n / 2);   // -3
    Out[7] = (uint)(int)(n % 2);   // -1
    // 8: unsigned 64-bit division by zero gives all ones, no trap.
    uint64_t z = zero;
    Out[8] = (uint)((m / z) >> 32);   // 0xFFFFFFFF
    // 9, 10: int → int64_t sign-extends, uint → uint64_t zero-extends.
    int neg = -1;
    int64_t wide = neg;
    uint big = 0xFFFFFFFFu;
    uint64_t uwide = big;
    Out[9] = (uint)(wide >> 32);     // 0xFFFFFFFF (arithmetic shift)
    Out[10] = (uint)(uwide >> 32);   // 0
    // 11: signed and unsigned 64-bit comparisons.
    int64_t sm = -1;
    uint64_t um = 0xFFFFFFFFFFFFFFFF;
    Out[11] = (uint)(sm < 1) + 2 * (uint)(um > 1);   // 3
    // 12, 13: an unsuffixed literal converted to double keeps its written precision
    // (0.1 as a double, not the float 0.1 widened): bits 0x3FB999999999999A.
    double tenth = 0.1;
    uint lo, hi;
    asuint(tenth, lo, hi);
    Out[12] = lo;   // 0x9999999A = 2576980378
    Out[13] = hi;   // 0x3FB99999 = 1069128089
    // 14: ten additions of 0.1 in double give 0.9999999999999999; ×1e16 = 9999999999999998.
    double s = 0;
    for (int i = 0; i < 10; i++) {
        s += 0.1;
    }
    Out[14] = (uint)((int64_t)(s * 1e16) - 9999999999999990);   // 8
    // 15: fma rounds once: (1 + 2^-30)(1 − 2^-30) − 1 = −2^-60 fused, 0 unfused (the product
    // rounds to 1), so nothing is contracted behind the shader's back.
    double e = 1.0l / 1073741824.0l;
    double fused = fma(1 + e, 1 - e, -1);
    double plain = (1 + e) * (1 - e) - 1;
    Out[15] = (uint)(fused < 0) + 2 * (uint)(plain == 0);   // 3
    // 16: double → float rounds toward zero: 1 + 0.75·2^-23 becomes 1.0, not 1 + 2^-23.
    double d = 1.0l + 0.75l / 8388608.0l;
    Out[16] = asuint((float)d);   // 0x3F800000 = 1065353216
    // 17: a finite double beyond float's range becomes the largest finite float.
    Out[17] = asuint((float)1e300l);   // 0x7F7FFFFF = 2139095039
    // 18: float → int64_t saturates.
    int64_t sat = (int64_t)1e30f;
    Out[18] = (uint)(sat >> 32);   // 0x7FFFFFFF = 2147483647
    // 19: int64_t with float → float (C's rule): -3 / 2.0 = -1.5.
    int64_t three = -3;
    Out[19] = asuint((float)(three / 2.0));   // 0xBFC00000 = 3217031168
    // 20: abs and max on 64-bit integers.
    int64_t far = -5000000000;
    uint64_t mx = max((uint64_t)3, (uint64_t)5000000000);
    Out[20] = (uint)(abs(far) - 4000000000) + (uint)(mx >> 32);   // 1000000000 + 1
    // 21: asdouble joins two words: 1.0 and 3.0.
    Out[21] = 10 * (uint)asdouble(0, 0x40080000) + (uint)(asdouble(0, 0x3FF00000) == 1.0);   // 31
    // 22: unsigned 64-bit multiplication wraps: (2^64 − 1)·3 = 2^64 − 3.
    Out[22] = (uint)(um * 3);   // 0xFFFFFFFD = 4294967293
    // 23, 24: FNV-1a("a") = 0xAF63DC4C8601EC8C; the offset basis is a uint64_t literal.
    uint64_t h = Fnv1a(0xcbf29ce484222325, 0x61);
    Out[23] = (uint)h;           // 0x8601EC8C = 2248273036
    Out[24] = (uint)(h >> 32);   // 0xAF63DC4C = 2942557260
    // 25: a struct with a double field and an array of int64_t.
    Sample smp;
    smp.weight = 2.5;
    smp.count = 3;
    int64_t arr[3] = { 1, 2, 3 };
    Out[25] = (uint)(smp.weight * smp.count) + (uint)(arr[0] + arr[1] + arr[2]);   // 7 + 6
    // 26: ++ on a uint64_t carries into the high word.
    uint64_t c = 0xFFFFFFFFu;
    c++;
    Out[26] = (uint)(c >> 32);   // 1
}
//@ buffer: Out = 27
//@ expect-buffer: Out = 0 1 878082192 18 5000000 2147483649 4294967293 4294967295 4294967295 4294967295 0 3 2576980378 1069128089 8 3 1065353216 2139095039 2147483647 3217031168 1000000001 31 4294967293 2248273036 2942557260 13 1

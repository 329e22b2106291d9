//@ test: run
//@ dispatch: 1
//@ buffer: Out = 3
// Member function templates, called with explicit template arguments: a type parameter (one
// instance per type), a constant one, and one instance reading and writing the object's fields.
RWStructuredBuffer<float> Out;

struct Packed {
    uint bits;
    template<typename T> T As() { return (T)bits; }
    template<uint Shift> uint Field() { return (bits >> Shift) & 0xFF; }
    template<typename T> void Set(T v) { bits = (uint)v; }
};

[shader("raygeneration")]
void RG() {
    Packed p;
    p.bits = 0x1234;
    Out[0] = p.As<float>() + p.As<int>();
    Out[1] = p.Field<8>() * 1000 + p.Field<0>();
    p.Set<float>(7.5);
    Out[2] = p.bits;
}
//@ expect-buffer: Out = 9320 18052 7

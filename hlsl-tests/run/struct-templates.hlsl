//@ test: run
//@ dispatch: 1
//@ buffer: Out = 5
// Struct templates: one struct per set of template arguments (`Pair<float>`, `Pair<int2>`,
// `Entry<uint, float3>`), with methods instantiated along, usable as parameters of function
// templates (given explicitly, or deduced: `First(r)` with `r` a `Pair<float>` makes T float).
RWStructuredBuffer<float> Out;
template<typename T> struct Pair {
    T a;
    T b;
    T Sum() { return a + b; }
    void Swap() { T t = a; a = b; b = t; }
};
template<typename K, typename V> struct Entry { K key; V value; };
template<typename T> T First(Pair<T> p) { return p.a; }
[numthreads(1,1,1)]
void CS() {
    Pair<float> p;
    p.a = 1.5; p.b = 2;
    Out[0] = p.Sum();
    p.Swap();
    Out[1] = p.a;
    Pair<int2> q;
    q.a = int2(1, 2); q.b = int2(3, 4);
    Out[2] = q.Sum().y;
    Entry<uint, float3> e;
    e.key = 7; e.value = float3(0, 1, 2);
    Out[3] = e.key + e.value.z;
    Pair<float> r = { 5, 6 };
    Out[4] = First<float>(r) + First(r) * 10;   // 5 + 50
}
//@ expect-buffer: Out = 3.5 2 6 9 55

//@ test: run
//@ dispatch: 1
//@ buffer: Out = 7
// Constant template parameters (HLSL 2021): `template<uint N>` values are constants in the
// instance, usable in expressions, array sizes and further template arguments; one instance
// per value (`Sum<3>` and `Sum<4>` differ), with type and constant parameters mixed. A struct
// template with a constant parameter sizes its array member, and a function template deduces
// both its type and its constant parameter from a `Ring<float, 3>` argument.
RWStructuredBuffer<float> Out;

template<uint N> float Sum(float x) {
    float a[N];
    float s = 0;
    for (uint i = 0; i < N; i++) {
        a[i] = x + i;
        s += a[i];
    }
    return s;
}

template<typename T, int K> T Scale(T v) { return v * K; }

template<uint N> uint Twice() { return Sum<N * 2>(0) > 0 ? N * 2 : 0; }

template<typename T, uint N> struct Ring {
    T items[N];
    uint Size() { return N; }
};

template<typename T, uint N> T Last(Ring<T, N> r) { return r.items[N - 1]; }

[numthreads(1, 1, 1)]
void CS() {
    Out[0] = Sum<3>(1);              // 1 + 2 + 3
    Out[1] = Sum<4>(1);              // 1 + 2 + 3 + 4
    Out[2] = Scale<float, -2>(1.5);  // -3
    Out[3] = Scale<int, 3>(5);       // 15
    Out[4] = Twice<3>();             // Sum<6> instantiated from inside: 6
    Ring<float, 3> r;
    r.items[0] = 10; r.items[1] = 20; r.items[2] = 30;
    Out[5] = r.Size();               // 3
    Out[6] = Last(r);                // 30
}
//@ expect-buffer: Out = 6 10 -3 15 6 3 30

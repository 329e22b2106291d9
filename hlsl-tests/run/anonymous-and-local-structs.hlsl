//@ test: run
//@ dispatch: 1
//@ buffer: Out = 4
// Structs without names and structs defined in function bodies: an anonymous struct member
// (`struct { … } inner;`), an anonymous member without a declarator whose fields belong to the
// enclosing struct (C11), a named struct defined in a body, and an anonymous local one.
RWStructuredBuffer<float> Out;

struct Material {
    struct { float3 color; float weight; } base;
    struct { float roughness; float metal; };
    float ior;
};

float Lobe(float x) {
    struct Lobe2 { float a; float b; };
    Lobe2 l;
    l.a = x;
    l.b = 2 * x;
    return l.a + l.b;
}

[shader("raygeneration")]
void RG() {
    Material m = (Material)0;
    m.base.color = float3(1, 2, 3);
    m.base.weight = 0.5;
    m.roughness = 0.25;
    m.metal = 1;
    m.ior = 1.5;
    struct { uint count; float sum; } acc;
    acc.count = 3;
    acc.sum = m.base.color.z + m.ior;
    Out[0] = dot(m.base.color, 1) * m.base.weight;
    Out[1] = m.roughness + m.metal;
    Out[2] = Lobe(2) + Lobe(1);
    Out[3] = acc.sum * acc.count;
}
//@ expect-buffer: Out = 3 1.25 9 13.5

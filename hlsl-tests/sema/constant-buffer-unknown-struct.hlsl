//@ test: check
// `ConstantBuffer<T>` of a struct nobody declared (an engine file left behind by a refactor):
// the undeclared name is an unknown type, as DXC says, not a malformed template.
ConstantBuffer<AdaptiveConstants> CB : register(b0);
//             ^^^^^^^^^^^^^^^^^ error[E0201]: unknown type `AdaptiveConstants`
RWStructuredBuffer<float> Out;

[numthreads(1, 1, 1)]
void CS() {
    Out[0] = 1;
}

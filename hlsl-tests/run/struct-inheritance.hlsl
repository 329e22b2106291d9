//@ test: run
//@ dispatch: 1
//@ buffer: Out = 7
// Struct inheritance as DXC lays it out: a derived struct starts with its base's fields, so a
// `StructuredBuffer<Light>` element is { intensity, color, radius } (5 words). Methods are
// inherited and run on the object viewed as the base; a method with the same name and
// parameter count hides the base's for calls on the derived struct, but calls inside a base
// method bind to the base's own (no virtual dispatch, as in C++ and DXC); chains of bases
// work; an interface only checks that its methods exist (the material style of DXR demos:
// `struct Metal : IMaterial`).
/*@run
[buffers.Lights]
data = [2.0, 1.0, 0.5, 0.25, 3.0,   4.0, 0.0, 1.0, 0.0, 5.0]
*/
interface IEmitter {
    float Power();
};
struct Emitter : IEmitter {
    float intensity;
    float Power() { return intensity; }
    float Doubled() { return 2 * Power(); }
};
struct Light : Emitter {
    float3 color;
    float radius;
    float Power() { return intensity * radius; }   // hides Emitter::Power
    float Boost() { return Doubled() + radius; }   // an inherited method called on `this`
};
struct Spot : Light {
    float angle;
};
StructuredBuffer<Light> Lights;
RWStructuredBuffer<float> Out;

[numthreads(1, 1, 1)]
void CS() {
    Light a = Lights[0];
    Out[0] = a.intensity + a.color.y * 10 + a.radius * 100;   // 2 + 5 + 300
    Out[1] = a.Power();                                        // 2 · 3
    Out[2] = a.Doubled();   // Emitter::Doubled calls Emitter::Power: 2 · 2
    Emitter e;
    e.intensity = 7;
    Out[3] = e.Doubled();                                      // 14
    Spot s;
    s.intensity = Lights[1].intensity;
    s.radius = Lights[1].radius;
    s.angle = 0.5;
    Out[4] = s.Power() * s.angle;    // Light::Power, two levels up: 4 · 5 · 0.5
    Out[5] = Lights[1].color.z;                                // 0 1 0 → 0
    Out[6] = a.Boost();                                        // 2 · 2 + 3
}
//@ expect-buffer: Out = 307 6 4 14 10 0 7

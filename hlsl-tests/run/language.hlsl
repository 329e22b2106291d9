//@ test: run
//@ size: 4x1
// Language features real shaders use: namespaces with `::`, enums (plain and `enum class`),
// `using` aliases, struct methods, default arguments, `switch` with fallthrough, loop
// attributes and `[[vk::…]]` attributes (accepted, no meaning on the CPU).
RWTexture2D<float4> outTex;

namespace Shading {
    enum Mode { Flat = 1, Scaled, Doubled = 5 };
    enum class Channel { Red, Green, Blue };
    using Color = float3;

    struct Material {
        Color albedo;
        float gain;
        Color shade(float k = 1.0) { return albedo * gain * k; }
        void brighten() { gain = gain * 2; }
    };

    float weight(Mode m, float x = 3) { return m == Scaled ? x : 1; }
}

float pick(uint sel) {
    float r = 0;
    [branch] switch (sel) {
    case 0:
        r += 1;          // falls through
    case 1:
        r += 10;
        break;
    case 2:
    case 3:
        r = 100;
        break;
    default:
        r = -1;
    }
    return r;
}

[[vk::binding(0)]] RWTexture2D<float> unused;

[shader("raygeneration")]
void RG() {
    uint x = DispatchRaysIndex().x;
    Shading::Material m = { float3(0.5, 0.25, 1), 2 };
    float4 r = 0;
    if (x == 0) {
        r = float4(m.shade(), Shading::weight(Shading::Scaled));
    } else if (x == 1) {
        m.brighten();
        r = float4(m.shade(0.5), (float)Shading::Channel::Blue + Shading::Doubled);
    } else if (x == 2) {
        r = float4(pick(0), pick(1), pick(3), pick(9));
    } else {
        float s = 0;
        [unroll] for (int i = 0; i < 4; i++) { s += i; }
        [loop] while (s < 100) { s *= 2; }
        r = float4(s, Shading::weight(Shading::Flat, 7), Shading::weight(Shading::Scaled, 7), 0);
    }
    outTex[DispatchRaysIndex().xy] = r;
}
//@ expect-pixel: 0 0 = 1 0.5 2 3
//@ expect-pixel: 1 0 = 1 0.5 2 7
//@ expect-pixel: 2 0 = 11 10 100 -1
//@ expect-pixel: 3 0 = 192 1 7 0

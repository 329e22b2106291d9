//@ test: check
// One intersection shader reports one attribute struct, also through helpers; two different
// intersection shaders may use different ones.
struct Sphere { float3 n; };
struct Box { float2 uv; };

void ReportBox(float t) {
    Box b = { float2(0, 0) };
    ReportHit(t, 1, b);
//                  ^ error[E0404]: intersection shader `Mixed` reports `Box` here but `Sphere` elsewhere: every ReportHit of one intersection shader passes the same attribute struct
}

[shader("intersection")]
void Mixed() {
    Sphere s = { float3(0, 0, 1) };
    ReportHit(1.0, 0, s);
    ReportBox(2.0);
}

[shader("intersection")]
void OnlyBoxes() { ReportBox(3.0); }

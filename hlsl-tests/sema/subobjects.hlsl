//@ test: check
// Subobject errors: a hit group naming a shader the library lacks or one of the wrong stage,
// and initializers of the wrong shape.
TriangleHitGroup Missing = { "", "NoSuchShader" };
//               ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0247]: hit group `Missing` names `NoSuchShader` as its closesthit shader, but the library has no closesthit shader of that name
TriangleHitGroup WrongStage = { "CH", "CH" };
//               ^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0247]: hit group `WrongStage` names `CH` as its anyhit shader, but the library has no anyhit shader of that name
RaytracingShaderConfig TooShort = { 16 };
//                     ^^^^^^^^^^^^^^^^^ error[E0247]: a `RaytracingShaderConfig` takes 2 integers
RaytracingPipelineConfig NotANumber = { "1" };
//                       ^^^^^^^^^^^^^^^^^^^^ error[E0247]: a `RaytracingPipelineConfig` takes 1 integer
struct P { float4 c; };

[shader("closesthit")]
void CH(inout P p, BuiltInTriangleIntersectionAttributes a) { p.c = 1; }

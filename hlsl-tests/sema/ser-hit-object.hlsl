//@ test: check
// Shader execution reordering's rules at compile time (spec/pipeline.md, "Shader execution
// reordering"): a hit object stays in private memory (not a buffer element, payload or
// attribute), the methods and static functions are named from the table with suggestions,
// the arguments are checked, the names are in namespace `dx`, and hit objects come only from
// the static functions or a declaration (no casts, no initializer lists).
RaytracingAccelerationStructure scene;
    RWStructuredBuffer<dx::HitObject> Stored;
//  ^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0257]: a `dx::HitObject` cannot be a buffer element
//  = a hit object lives in one invocation's private memory (locals, parameters, return values); it cannot be stored in buffers, groupshared memory, constant buffers, payloads, attributes or callable parameters
struct Holder { dx::HitObject h; float v; };
struct P { float v; };

[shader("raygeneration")]
void RG() {
    RayDesc r = (RayDesc)0;
    P p = { 0 };
    dx::HitObject h = dx::HitObject::TraceRay(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
    bool b = h.IsHitt();
//             ^^^^^^ error[E0223]: `dx::HitObject` has no method `IsHitt`
//             = help: did you mean `IsHit`?
    dx::HitObject g = dx::HitObject::Trace(scene, RAY_FLAG_NONE, 0xFF, 0, 1, 0, r, p);
//                    ^^^^^^^^^^^^^^^^^^^^ error[E0223]: `dx::HitObject` has no static function `Trace`
//                    = help: did you mean `TraceRay`?
    dx::MaybeReorderThread(h, 1, 40);
//                               ^^ error[E0235]: 40 coherence hint bits: the hint has 32
    dx::HitObject::Invoke(3, p);
//                        ^ error[E0235]: the first argument of `Invoke` must be a `dx::HitObject`, found `int`
    uint c = h.LoadLocalRootTableConstant(2);
//                                        ^ error[E0235]: root constant offset 2 is not a multiple of 4
    MaybeReorderThread(1, 2);
//  ^^^^^^^^^^^^^^^^^^ error[E0200]: cannot find `MaybeReorderThread` in this scope
//  = help: did you mean `dx::MaybeReorderThread`?
//  = shader execution reordering is in namespace `dx`: write `dx::` before it, or `using namespace dx;`
    Holder hold;
    dx::HitObject::Invoke(h, hold);
//                           ^^^^ error[E0257]: a `dx::HitObject` cannot be in a payload
//                           = a hit object lives in one invocation's private memory (locals, parameters, return values); it cannot be stored in buffers, groupshared memory, constant buffers, payloads, attributes or callable parameters
    dx::HitObject made = dx::HitObject(1);
//                       ^^^^^^^^^^^^^^^^ error[E0232]: `dx::HitObject` cannot be made by a cast
//                       = use dx::HitObject::TraceRay, MakeMiss, MakeNop or FromRayQuery, or declare one (a NOP)
    dx::HitObject zeroed = (dx::HitObject)0;
//                         ^^^^^^^^^^^^^^^^ error[E0232]: `dx::HitObject` cannot be made by a cast
//                         = use dx::HitObject::TraceRay, MakeMiss, MakeNop or FromRayQuery, or declare one (a NOP)
    dx::HitObject listed = { 1, 2 };
//                         ^^^^^^^^ error[E0232]: a `dx::HitObject` is not made from an initializer list
//                         = use dx::HitObject::TraceRay, MakeMiss, MakeNop or FromRayQuery, or declare one (a NOP)
}

[shader("closesthit")]
void CH(inout Holder p, BuiltInTriangleIntersectionAttributes a) { }
//            ^^^^^^ error[E0257]: a `dx::HitObject` cannot be the payload of a closesthit shader
//            = a hit object lives in one invocation's private memory (locals, parameters, return values); it cannot be stored in buffers, groupshared memory, constant buffers, payloads, attributes or callable parameters

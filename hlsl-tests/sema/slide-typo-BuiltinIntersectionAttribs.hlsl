//@ test: check
// The slide's attribute struct name; the built-in is BuiltInTriangleIntersectionAttributes.
struct Payload { float3 color; };

[shader("closesthit")]
void RayClosestHit(inout Payload data,
                   BuiltinIntersectionAttribs attribs)
//                 ^^^^^^^^^^^^^^^^^^^^^^^^^^ error[E0201]: unknown type `BuiltinIntersectionAttribs`
//                 = help: did you mean `BuiltInTriangleIntersectionAttributes`?
{
    data.color = float3(1, 0, 0);
}

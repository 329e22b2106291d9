//@ test: check
// The slide's ray direction uses `wsCamZ`; the camera basis is wsCamU, wsCamV, wsCamW.
cbuffer RayGenData { float3 wsCamPos; float3 wsCamU, wsCamV, wsCamW; };

float3 dir(float2 ndc) {
    return ndc.x * wsCamU + ndc.y * wsCamV + wsCamZ;
//                                           ^^^^^^ error[E0200]: cannot find `wsCamZ` in this scope
//                                           = help: did you mean `wsCamW`?
}

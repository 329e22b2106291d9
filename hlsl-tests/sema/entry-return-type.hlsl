//@ test: check
// Entry points return void.
struct P { float4 c; };
[shader("miss")]
float Miss(inout P p) { return 1; }
//^^^^^ error[E0301]: a miss shader must return `void`

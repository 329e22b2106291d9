//@ test: check
// packoffset errors: a malformed register, a member that would straddle a register, and two
// members on the same bytes.
cbuffer A {
    float a : packoffset(t0);
//            ^^^^^^^^^^^^^^ error[E0245]: malformed `packoffset`
    float3 b : packoffset(c4.z);
//             ^^^^^^^^^^^^^^^^ error[E0245]: `b` does not fit at this packoffset: it would straddle a 16-byte register
    float c : packoffset(c2.x);
    float d : packoffset(c2.x);
//        ^ error[E0245]: `d` overlaps `c` in the constant buffer
};

[shader("raygeneration")]
void RG() {}

//@ test: check
// Payload access qualifiers: one `read` and one `write` list per field, of the payload stages.
struct [raypayload] P {
    float a : read(caller) : write(miss, closesthit);
    float b : read(caller);
//        ^ error[E0249]: field `b` needs one `write(…)` qualifier, found 0
//        = `field : read(stages) : write(stages)`, stages from anyhit, closesthit, miss and caller
    float c : read(raygen) : write(miss);
//                 ^^^^^^ error[E0249]: `raygen` is not a payload stage
//                 = `field : read(stages) : write(stages)`, stages from anyhit, closesthit, miss and caller
    float d : peek(caller) : read(miss) : write(miss);
//            ^^^^ error[E0249]: unknown payload access qualifier `peek`
//            = `field : read(stages) : write(stages)`, stages from anyhit, closesthit, miss and caller
};
RWStructuredBuffer<float> Out;

[numthreads(1, 1, 1)]
void CS() {
    float x : read(caller) = 1;
//            ^^^^ error[E0249]: `read(…)` qualifies payload struct fields only
//            = `field : read(stages) : write(stages)`, stages from anyhit, closesthit, miss and caller
    Out[0] = x;
}

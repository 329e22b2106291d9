//@ test: check
// Every path must return a value (E0238); the analysis follows `switch` with fallthrough and
// `default`, loops that never end, and `if`/`else`, as C compilers and DXC do.
float Switched(uint k) {
    switch (k) {
        case 0: return 1.0;
        case 1: { if (k > 3) return 4.0; else return 5.0; }
        default: return 2.0;
    }
}

float FallsToDefault(uint k) {
    switch (k) {
        case 0:
        default:
            return 2.0;
    }
}

float Forever(uint k) {
    [loop] while (true) {
        if (k > 2) return 1.0;
        k++;
    }
}

float NoDefault(uint k) {
//    ^^^^^^^^^ error[E0238]: `NoDefault` may reach its end without returning a value
    switch (k) {
        case 0: return 1.0;
    }
}

float BreaksOut(uint k) {
//    ^^^^^^^^^ error[E0238]: `BreaksOut` may reach its end without returning a value
    switch (k) {
        case 0: break;
        default: return 2.0;
    }
}

float LoopBreaks(uint k) {
//    ^^^^^^^^^^ error[E0238]: `LoopBreaks` may reach its end without returning a value
    for (;;) {
        if (k > 2) break;
        k++;
    }
}

RWStructuredBuffer<float> Out;

[numthreads(1, 1, 1)]
void CS() {
    Out[0] = Switched(0) + FallsToDefault(1) + Forever(3) + NoDefault(0) + BreaksOut(1) + LoopBreaks(0);
}

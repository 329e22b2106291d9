//@ test: run
//@ dispatch: 1
//@ buffer: Out = 6
// `continue` inside a `switch` continues the enclosing loop (also from a nested switch), and
// `static` locals keep their value between calls within one invocation: initialised the first
// time the declaration runs, zeroed when the entry starts.
RWStructuredBuffer<int> Out;

int Next() {
    static int counter = 100;   // initialised once, on the first call
    counter += 1;
    return counter;
}

int Plain() {
    static int n;               // no initializer: starts at 0
    return ++n;
}

[numthreads(1, 1, 1)]
void CS(uint3 id : SV_DispatchThreadID) {
    int sum = 0;
    int visited = 0;
    for (int i = 0; i < 6; i++) {
        switch (i % 3) {
        case 0:
            continue;           // skips the `visited` count below
        case 1:
            sum += 10;
            break;
        default:
            switch (i) {
            case 5:
                continue;       // continues the for loop from a nested switch
            default:
                sum += 100;
            }
            sum += 1000;
        }
        visited += 1;
    }
    Out[0] = sum;               // i = 1, 4: +10 each; i = 2: +100 +1000; i = 5: skipped
    Out[1] = visited;           // i = 1, 2, 4
    int a = Next();
    int b = Next();
    Out[2] = a;
    Out[3] = b;
    Out[4] = Plain() + 10 * Plain();
    int k = 0;
    do {
        k++;
        switch (k) {
        case 2:
            continue;           // do-while: continue goes to the condition
        }
    } while (k < 4);
    Out[5] = k;
}
//@ expect-buffer: Out = 1120 3 101 102 21 4

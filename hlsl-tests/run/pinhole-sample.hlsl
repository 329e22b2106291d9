//@ test: run
//@ render: ../../samples/pinhole
//@ size: 64x64
// The sample from the talk, rendered through its run file: red where the octahedron is, blue
// around it. Pixel centres are checked exactly (the shaders write constant colours).
//@ expect-pixel: 32 32 = 1 0 0 1
//@ expect-pixel: 32 20 = 1 0 0 1
//@ expect-pixel: 0 0 = 0 0 1 1
//@ expect-pixel: 63 0 = 0 0 1 1
//@ expect-pixel: 0 63 = 0 0 1 1
//@ expect-pixel: 63 63 = 0 0 1 1
//@ expect-pixel: 5 32 = 0 0 1 1

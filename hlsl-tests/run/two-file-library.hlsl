//@ test: run
//@ render: scenes/two-files.toml
// Run files may name several shader files (`shader = [...]`), compiled into one library like
// the DXIL libraries of one state object: the second file's closest-hit and miss shaders use the
// first file's payload struct; macros stay in their file. Pixel 0 hits the quad at t = 3,
// pixel 1 looks away and misses.
//@ expect-pixel: 0 0 = 3 1 0 1
//@ expect-pixel: 1 0 = 0 0 1 1

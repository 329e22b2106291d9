// Part of sema/include-bomb.hlsl: the last header.
static const float kBombLeaf = 1;

// Shared by the preprocessor cases.
#pragma once
#define COMMON_INCLUDED 1
struct Payload { float3 color; };
#define RED float3(1, 0, 0)

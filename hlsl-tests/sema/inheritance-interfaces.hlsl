//@ test: check
// Struct inheritance and interfaces: a struct must define every method its interfaces declare
// (same name and parameter count), bases must be structs or interfaces, interfaces hold no
// fields, and values of interface type are not supported (interfaces only constrain structs).
RWStructuredBuffer<float> Out;
interface IShape {
    float Area();
    float Scaled(float k);
};
interface IBad { float x; };
//               ^^^^^^^^ error[E0248]: interface `IBad` declares a field
struct Square : IShape {
//     ^^^^^^ error[E0248]: `Square` does not define `Scaled` of interface `IShape` (1 parameter)
    float side;
    float Area() { return side * side; }
    float Scaled() { return 2 * side; }
};
struct Odd : Missing { float v; };
//           ^^^^^^^ error[E0201]: unknown base `Missing`: not a struct or interface
float Measure(IShape s) { return 0; }
//            ^^^^^^ error[E0211]: values of interface type `IShape` are not supported yet
//            = an interface constrains the structs that derive from it; use the struct type

[numthreads(1, 1, 1)]
void CS() {
    Square s;
    s.side = 2;
    Out[0] = s.Area();
}

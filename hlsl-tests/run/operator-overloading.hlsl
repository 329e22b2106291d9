//@ test: run
//@ dispatch: 1
//@ buffer: Out = 12
// HLSL 2021 member operators: binary and unary ones, overloads chosen by the operand's type
// (`c * c` and `c * 2.0`), C precedence between them, `operator==` returning bool,
// `operator[]`, and an operator inherited from a base struct.
RWStructuredBuffer<float> Out;

struct Complex {
    float re;
    float im;
    Complex operator+(Complex o) { Complex r = { re + o.re, im + o.im }; return r; }
    Complex operator-(Complex o) { Complex r = { re - o.re, im - o.im }; return r; }
    Complex operator-() { Complex r = { -re, -im }; return r; }
    Complex operator*(Complex o) {
        Complex r = { re * o.re - im * o.im, re * o.im + im * o.re };
        return r;
    }
    Complex operator*(float s) { Complex r = { re * s, im * s }; return r; }
    bool operator==(Complex o) { return re == o.re && im == o.im; }
    float operator[](uint i) { return i == 0 ? re : im; }
};

struct Tagged : Complex {
    uint tag;
};

Complex Make(float re, float im) { Complex c = { re, im }; return c; }

[numthreads(1, 1, 1)]
void CS() {
    Complex a = Make(1, 2);
    Complex b = Make(3, -1);
    Complex s = a + b * a;          // (1, 2) + (3 + 2, 6 - 1) = (6, 7)
    Complex d = -(a - b) * 2.0;     // -(-2, 3) * 2 = (4, -6)
    Out[0] = s.re;
    Out[1] = s.im;
    Out[2] = d.re;
    Out[3] = d.im;
    Out[4] = (a == Make(1, 2)) ? 1 : 0;
    Out[5] = (a == b) ? 1 : 0;
    Out[6] = b[0];
    Out[7] = b[1];
    Tagged t;
    t.re = 5;
    t.im = 6;
    t.tag = 9;
    Complex u = t + a;              // Complex::operator+ on the base of a Tagged
    Out[8] = u.re;
    Out[9] = u.im;
    Out[10] = (Make(2, 0) * Make(0, 1))[1];
    Out[11] = t.tag;
}
//@ expect-buffer: Out = 6 7 4 -6 1 0 3 -1 6 8 2 9

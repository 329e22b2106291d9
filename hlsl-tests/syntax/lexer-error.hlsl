//@ test: check
// An unknown character is reported once, by the lexer, and parsing goes on.
float f(float x) {
    return x @ 2;
//           ^ error[E0001]: unexpected character `@`
}

//@ test: check
// The parser recovers at statements and declarations, so both errors are reported.
void f() {
    int a = ;
//          ^ error[E0002]: syntax error: expected an expression, found `;`
    int b = 1;
    float c = 2 +;
//               ^ error[E0002]: syntax error: expected an expression, found `;`
}

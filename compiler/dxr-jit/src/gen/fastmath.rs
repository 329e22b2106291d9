//! `math = "fast"`: `sin`, `cos`, `exp2` and `log2` of float2/3/4 values as inline SIMD code
//! on all lanes at once instead of one host call per lane, within D3D's tolerances
//! (spec/precision.md): sin/cos absolute error ≤ 0.0008 on [−100π, 100π] (here ≤ 10^-5), exp2
//! and log2 a few ulps. Scalars stay host calls (inline scalar code measured no faster).
//! Special values follow the host functions: NaN in → NaN out, log2(0) = −∞, log2(x < 0) =
//! NaN, log2(∞) = ∞, exp2(∞) = ∞, exp2(−∞) = 0.

use super::*;

/// π split for Cody–Waite reduction: `k·PI_A` and `k·PI_B` are exact for |k| < 2^12.
const PI_A: f32 = 3.140625;
const PI_B: f32 = 0.000_967_502_6;
const PI_C: f32 = 1.509_958e-7;

impl Gen<'_, '_> {
    fn vf(&mut self, v: f32) -> Value {
        let c = self.b.ins().f32const(v);
        self.b.ins().splat(types::F32X4, c)
    }

    fn vi(&mut self, v: i32) -> Value {
        let c = self.b.ins().iconst(types::I32, v as i64);
        self.b.ins().splat(types::I32X4, c)
    }

    fn as_int(&mut self, x: Value) -> Value {
        self.bitcast_to(x, types::I32X4)
    }

    fn as_float(&mut self, x: Value) -> Value {
        self.bitcast_to(x, types::F32X4)
    }

    /// Lane-wise `cond ? a : b` for an `fcmp` mask.
    fn vsel(&mut self, cond: Value, a: Value, b: Value) -> Value {
        let m = self.as_float(cond);
        self.b.ins().bitselect(m, a, b)
    }

    /// `c[0] + x·c[1] + x²·c[2] + …` by Estrin's scheme: pairs `c[2i] + x·c[2i+1]` combined
    /// with x², x⁴, … — a dependency chain of about log₂(n) multiply-adds instead of n.
    fn vpoly(&mut self, x: Value, c: &[f32]) -> Value {
        let mut terms: Vec<Value> = c
            .chunks(2)
            .map(|pair| {
                let a = self.vf(pair[0]);
                match pair.get(1) {
                    Some(&b) => {
                        let bv = self.vf(b);
                        let m = self.b.ins().fmul(x, bv);
                        self.b.ins().fadd(a, m)
                    }
                    None => a,
                }
            })
            .collect();
        let mut pw = self.b.ins().fmul(x, x);
        while terms.len() > 1 {
            let mut next = Vec::with_capacity(terms.len().div_ceil(2));
            for pair in terms.chunks(2) {
                next.push(match pair {
                    [a, b] => {
                        let m = self.b.ins().fmul(pw, *b);
                        self.b.ins().fadd(*a, m)
                    }
                    _ => pair[0],
                });
            }
            terms = next;
            if terms.len() > 1 {
                pw = self.b.ins().fmul(pw, pw);
            }
        }
        terms[0]
    }

    /// `round(x)` (to nearest even) as floats and as integers, for |x| < 2^22, by adding
    /// 1.5·2^23 (the sum's last mantissa bit is the unit). NaN gives NaN and any integer.
    fn vround(&mut self, x: Value) -> (Value, Value) {
        let magic = self.vf(12_582_912.0);
        let t = self.b.ins().fadd(x, magic);
        let k = self.b.ins().fsub(t, magic);
        let bits = self.as_int(t);
        let off = self.vi(-0x4B40_0000);
        (k, self.b.ins().iadd(bits, off))
    }

    /// sin(x): k = round(x/π), y = x − kπ in three parts, the Taylor polynomial to y⁹ on
    /// |y| ≤ π/2 (error ≤ 4·10^-6), the sign flipped for odd k. Inputs beyond |x| ≈ 10^6 lose
    /// the reduction (D3D's tolerance covers [−100π, 100π]).
    pub(super) fn fast_sin4(&mut self, x: Value) -> Value {
        let inv_pi = self.vf(std::f32::consts::FRAC_1_PI);
        let q = self.b.ins().fmul(x, inv_pi);
        let (k, ki) = self.vround(q);
        let mut y = x;
        for part in [PI_A, PI_B, PI_C] {
            let p = self.vf(part);
            let kp = self.b.ins().fmul(k, p);
            y = self.b.ins().fsub(y, kp);
        }
        let y2 = self.b.ins().fmul(y, y);
        let poly = self.vpoly(
            y2,
            &[1.0, -1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0, 1.0 / 362_880.0],
        );
        let s = self.b.ins().fmul(y, poly);
        let sign = self.b.ins().ishl_imm_u(ki, 31);
        let bits = self.as_int(s);
        let bits = self.b.ins().bxor(bits, sign);
        self.as_float(bits)
    }

    /// cos(x) = sin(x + π/2) (the sum's rounding costs at most half an ulp of x).
    pub(super) fn fast_cos4(&mut self, x: Value) -> Value {
        let h = self.vf(std::f32::consts::FRAC_PI_2);
        let s = self.b.ins().fadd(x, h);
        self.fast_sin4(s)
    }

    /// exp2(x): i = round(x), f = x − i ∈ [−½, ½], 2^f by its Taylor polynomial to f⁶
    /// (error ≤ 1.2·10^-7), scaled by 2^i as two powers of two so that overflow to ∞ and
    /// gradual underflow round once.
    pub(super) fn fast_exp24(&mut self, x: Value) -> Value {
        // Clamp by compare-and-select: a NaN compares false and passes through.
        let hi = self.vf(129.0);
        let lo = self.vf(-151.0);
        let over = self.b.ins().fcmp(FloatCC::GreaterThan, x, hi);
        let x = self.vsel(over, hi, x);
        let under = self.b.ins().fcmp(FloatCC::LessThan, x, lo);
        let x = self.vsel(under, lo, x);
        let (i, ii) = self.vround(x);
        let f = self.b.ins().fsub(x, i);
        let ln2 = std::f64::consts::LN_2;
        let c: Vec<f32> = (0..7)
            .map(|n| {
                let fact: f64 = (1..=n).map(f64::from).product();
                (ln2.powi(n) / fact) as f32
            })
            .collect();
        let p = self.vpoly(f, &c);
        let a = self.b.ins().sshr_imm_u(ii, 1);
        let bb = self.b.ins().isub(ii, a);
        let bias = self.vi(127);
        let pow2 = |g: &mut Self, e: Value| {
            let biased = g.b.ins().iadd(e, bias);
            let bits = g.b.ins().ishl_imm_u(biased, 23);
            g.as_float(bits)
        };
        let sa = pow2(self, a);
        let sb = pow2(self, bb);
        let r = self.b.ins().fmul(p, sa);
        self.b.ins().fmul(r, sb)
    }

    /// log2(x): x = m·2^e with m ∈ [√½, √2] (subnormals scaled by 2^24 first), ln m by the
    /// atanh series in t = (m − 1)/(m + 1) to t⁹ (error ≤ 10^-9), then e + ln m · log2(e).
    pub(super) fn fast_log24(&mut self, x: Value) -> Value {
        let min = self.vf(f32::MIN_POSITIVE);
        let sub = self.b.ins().fcmp(FloatCC::LessThan, x, min);
        let scale = self.vf(16_777_216.0);
        let xs = self.b.ins().fmul(x, scale);
        let xs = self.vsel(sub, xs, x);
        let bits = self.as_int(xs);
        let e8 = self.b.ins().ushr_imm_u(bits, 23);
        let bias = self.vi(127);
        let e = self.b.ins().isub(e8, bias);
        // The mask is all ones where subnormal: e − 24 there.
        let sub_i = self.as_int(sub);
        let k24 = self.vi(24);
        let adj = self.b.ins().band(sub_i, k24);
        let e = self.b.ins().isub(e, adj);
        let mant = self.vi(0x007F_FFFF);
        let one_bits = self.vi(0x3F80_0000);
        let mb = self.b.ins().band(bits, mant);
        let mb = self.b.ins().bor(mb, one_bits);
        let m = self.as_float(mb);
        let sqrt2 = self.vf(std::f32::consts::SQRT_2);
        let big = self.b.ins().fcmp(FloatCC::GreaterThan, m, sqrt2);
        let half = self.vf(0.5);
        let mh = self.b.ins().fmul(m, half);
        let m = self.vsel(big, mh, m);
        // The mask is −1 where big: e + 1 there.
        let big_i = self.as_int(big);
        let e = self.b.ins().isub(e, big_i);
        let one = self.vf(1.0);
        let num = self.b.ins().fsub(m, one);
        let den = self.b.ins().fadd(m, one);
        let t = self.b.ins().fdiv(num, den);
        let t2 = self.b.ins().fmul(t, t);
        let series = self.vpoly(t2, &[2.0, 2.0 / 3.0, 2.0 / 5.0, 2.0 / 7.0, 2.0 / 9.0]);
        let ln_m = self.b.ins().fmul(t, series);
        let log2e = self.vf(std::f32::consts::LOG2_E);
        let l = self.b.ins().fmul(ln_m, log2e);
        let ef = self.b.ins().fcvt_from_sint(types::F32X4, e);
        let r = self.b.ins().fadd(ef, l);
        let zero = self.vf(0.0);
        let inf = self.vf(f32::INFINITY);
        let ninf = self.vf(f32::NEG_INFINITY);
        let nan = self.vf(f32::NAN);
        let is_inf = self.b.ins().fcmp(FloatCC::Equal, x, inf);
        let r = self.vsel(is_inf, inf, r);
        let is_zero = self.b.ins().fcmp(FloatCC::Equal, x, zero);
        let r = self.vsel(is_zero, ninf, r);
        let neg = self.b.ins().fcmp(FloatCC::LessThan, x, zero);
        let r = self.vsel(neg, nan, r);
        let is_nan = self.b.ins().fcmp(FloatCC::Unordered, x, x);
        self.vsel(is_nan, x, r)
    }

    /// Whether `x` is a float vector the fast mode computes inline.
    fn fast_vector(&self, x: Value) -> bool {
        self.math == crate::MathMode::Fast && self.b.func.dfg.value_type(x) == types::F32X4
    }

    /// `sin`, `cos`, `exp2` or `log2` of a whole value: inline for float vectors in the fast
    /// mode, else a host call per lane.
    pub(super) fn transcendental(&mut self, op: dxr_abi::MathOp, t: &Type, x: Value) -> Value {
        use dxr_abi::MathOp as O;
        if self.fast_vector(x) {
            match op {
                O::Sin => return self.fast_sin4(x),
                O::Cos => return self.fast_cos4(x),
                O::Exp2 => return self.fast_exp24(x),
                O::Log2 => return self.fast_log24(x),
                _ => {}
            }
        }
        self.map1(t, ScalarKind::Float, x, &mut |g, l| {
            g.host_math(op, l, None)
        })
    }
}

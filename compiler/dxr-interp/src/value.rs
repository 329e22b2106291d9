//! Values as lanes of bits, and the scalar operations on them (the IR's semantics, lane by lane).

use dxr_ir::{BinaryOp, ScalarKind, Type, UnaryOp};

/// Lanes of a value: a scalar, a vector (one lane a component) or a row-major matrix. Each lane
/// holds its scalar's bits (`float` and 32-bit integers in the low 32 bits, `bool` as 0 or 1);
/// lanes past `n` are 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Val {
    pub(crate) l: [u64; 16],
    pub(crate) n: u8,
}

impl Val {
    pub(crate) fn zero(n: u8) -> Val {
        Val { l: [0; 16], n }
    }

    pub(crate) fn scalar(bits: u64) -> Val {
        let mut v = Val::zero(1);
        v.l[0] = bits;
        v
    }

    pub(crate) fn from_lanes(lanes: &[u64]) -> Val {
        let mut v = Val::zero(lanes.len() as u8);
        v.l[..lanes.len()].copy_from_slice(lanes);
        v
    }

    pub(crate) fn lanes(&self) -> &[u64] {
        &self.l[..self.n as usize]
    }

    pub(crate) fn f(&self, i: usize) -> f32 {
        f32::from_bits(self.l[i] as u32)
    }
}

/// Lanes of a type's value (a matrix: rows × columns; a RayQuery handle: 1).
pub(crate) fn lanes_of(t: &Type) -> u8 {
    match t {
        Type::Scalar(_) | Type::RayQuery(_) | Type::Resource(_) => 1,
        Type::Vector(_, n) => *n,
        Type::Matrix(_, r, c) => r * c,
        _ => 0,
    }
}

/// The scalar kind of a value type (RayQuery handles and resources in memory are `uint`).
pub(crate) fn kind_of(t: &Type) -> ScalarKind {
    t.scalar_kind().unwrap_or(ScalarKind::Uint)
}

pub(crate) fn fb(x: f32) -> u64 {
    x.to_bits() as u64
}

pub(crate) fn ff(x: u64) -> f32 {
    f32::from_bits(x as u32)
}

pub(crate) fn db(x: f64) -> u64 {
    x.to_bits()
}

pub(crate) fn dd(x: u64) -> f64 {
    f64::from_bits(x)
}

fn bits(k: ScalarKind) -> u32 {
    k.size() * 8
}

/// Truncates an integer result to the kind's width.
fn wrap(k: ScalarKind, x: u64) -> u64 {
    if k.is_64bit() {
        x
    } else {
        x & 0xFFFF_FFFF
    }
}

fn signed(k: ScalarKind, x: u64) -> i64 {
    if k.is_64bit() {
        x as i64
    } else {
        x as u32 as i32 as i64
    }
}

/// Whether `min`/`max` returns its first operand: IEEE 754-2019 minimum/maximum on two non-NaN
/// operands (−0 < +0), then the non-NaN operand wins (minNum/maxNum), as the JIT lowers them;
/// two NaNs give the first (the JIT's selects test the second's NaN last).
fn picks_first(
    x_nan: bool,
    y_nan: bool,
    less: bool,
    equal: bool,
    x_negative: bool,
    max: bool,
) -> bool {
    if y_nan {
        return true;
    }
    if x_nan {
        return false;
    }
    if equal {
        // Equal values differ only in the sign of a zero.
        return x_negative != max;
    }
    less != max
}

pub(crate) fn min_max_f64(x: f64, y: f64, max: bool) -> f64 {
    let first = picks_first(
        x.is_nan(),
        y.is_nan(),
        x < y,
        x == y,
        x.is_sign_negative(),
        max,
    );
    if first {
        x
    } else {
        y
    }
}

pub(crate) fn min_max_f32(x: f32, y: f32, max: bool) -> f32 {
    let first = picks_first(
        x.is_nan(),
        y.is_nan(),
        x < y,
        x == y,
        x.is_sign_negative(),
        max,
    );
    if first {
        x
    } else {
        y
    }
}

/// `min`/`max` of one lane.
pub(crate) fn min_max(k: ScalarKind, x: u64, y: u64, max: bool) -> u64 {
    match k {
        ScalarKind::Float => fb(min_max_f32(ff(x), ff(y), max)),
        ScalarKind::Double => db(min_max_f64(dd(x), dd(y), max)),
        _ if k.is_signed() => {
            let (a, b) = (signed(k, x), signed(k, y));
            wrap(k, if max { a.max(b) } else { a.min(b) } as u64)
        }
        _ => {
            if max {
                x.max(y)
            } else {
                x.min(y)
            }
        }
    }
}

/// A binary operator on one lane of kind `k` (comparisons give 0 or 1).
pub(crate) fn binary(op: BinaryOp, k: ScalarKind, x: u64, y: u64) -> u64 {
    use BinaryOp as B;
    if op.is_comparison() {
        let r = match k {
            ScalarKind::Float => cmp_f(op, ff(x) as f64, ff(y) as f64),
            ScalarKind::Double => cmp_f(op, dd(x), dd(y)),
            _ if k.is_signed() => cmp_ord(op, signed(k, x).cmp(&signed(k, y))),
            _ => cmp_ord(op, x.cmp(&y)),
        };
        return r as u64;
    }
    match k {
        ScalarKind::Float => {
            let (a, b) = (ff(x), ff(y));
            fb(match op {
                B::Add => a + b,
                B::Sub => a - b,
                B::Mul => a * b,
                B::Div => a / b,
                // x − y·trunc(x / y), each step rounded (the sign of x).
                B::Rem => a - b * (a / b).trunc(),
                _ => return int_binary(op, ScalarKind::Uint, x, y),
            })
        }
        ScalarKind::Double => {
            let (a, b) = (dd(x), dd(y));
            db(match op {
                B::Add => a + b,
                B::Sub => a - b,
                B::Mul => a * b,
                B::Div => a / b,
                B::Rem => a - b * (a / b).trunc(),
                _ => return int_binary(op, ScalarKind::Uint64, x, y),
            })
        }
        _ => int_binary(op, k, x, y),
    }
}

fn int_binary(op: BinaryOp, k: ScalarKind, x: u64, y: u64) -> u64 {
    use BinaryOp as B;
    let w = bits(k);
    let r = match op {
        B::Add => x.wrapping_add(y),
        B::Sub => x.wrapping_sub(y),
        B::Mul => x.wrapping_mul(y),
        B::Div | B::Rem => {
            // x / 0 gives all ones (D3D's unsigned rule, our policy for signed too); INT_MIN / −1
            // wraps.
            if wrap(k, y) == 0 {
                u64::MAX
            } else if k.is_signed() {
                let (a, b) = (signed(k, x), signed(k, y));
                let r = if k.is_64bit() {
                    if op == B::Div {
                        a.wrapping_div(b)
                    } else {
                        a.wrapping_rem(b)
                    }
                } else {
                    let (a, b) = (a as i32, b as i32);
                    (if op == B::Div {
                        a.wrapping_div(b)
                    } else {
                        a.wrapping_rem(b)
                    }) as i64
                };
                r as u64
            } else {
                let (a, b) = (wrap(k, x), wrap(k, y));
                if op == B::Div {
                    a / b
                } else {
                    a % b
                }
            }
        }
        B::Shl | B::Shr => {
            // Shift counts are masked to the operand width (DXC).
            let s = (y as u32) & (w - 1);
            if op == B::Shl {
                x << s
            } else if k.is_signed() {
                (signed(k, x) >> s) as u64
            } else {
                wrap(k, x) >> s
            }
        }
        B::And | B::LogicalAnd => x & y,
        B::Or | B::LogicalOr => x | y,
        B::Xor => x ^ y,
        _ => 0,
    };
    if k == ScalarKind::Bool {
        r & 1
    } else {
        wrap(k, r)
    }
}

fn cmp_f(op: BinaryOp, a: f64, b: f64) -> bool {
    use BinaryOp as B;
    match op {
        B::Eq => a == b,
        B::Ne => a != b,
        B::Lt => a < b,
        B::Le => a <= b,
        B::Gt => a > b,
        _ => a >= b,
    }
}

fn cmp_ord(op: BinaryOp, o: std::cmp::Ordering) -> bool {
    use std::cmp::Ordering::*;
    use BinaryOp as B;
    match op {
        B::Eq => o == Equal,
        B::Ne => o != Equal,
        B::Lt => o == Less,
        B::Le => o != Greater,
        B::Gt => o == Greater,
        _ => o != Less,
    }
}

pub(crate) fn unary(op: UnaryOp, k: ScalarKind, x: u64) -> u64 {
    match op {
        UnaryOp::Neg => match k {
            ScalarKind::Float => fb(-ff(x)),
            ScalarKind::Double => db(-dd(x)),
            _ => wrap(k, x.wrapping_neg()),
        },
        UnaryOp::Not => (x ^ 1) & 1,
        UnaryOp::BitNot => wrap(k, !x),
    }
}

/// `double` → `float` rounding toward zero, a finite overflow giving the largest finite float
/// (fact sheet §9.3).
pub(crate) fn demote(x: f64) -> f32 {
    let f = x as f32;
    if (f as f64).abs() > x.abs() {
        f32::from_bits(f.to_bits().wrapping_sub(1))
    } else {
        f
    }
}

/// Converts one lane between scalar kinds (float→int saturates, NaN → 0).
pub(crate) fn convert(x: u64, from: ScalarKind, to: ScalarKind) -> u64 {
    use ScalarKind::*;
    if from == to {
        return x;
    }
    let as_f64 = |x: u64| match from {
        Float => ff(x) as f64,
        _ => dd(x),
    };
    match (from, to) {
        (Bool, Float) => fb(x as u32 as f32),
        (Bool, Double) => db(x as u32 as f64),
        (Bool, _) => x,
        (Float | Double, Bool) => (as_f64(x) != 0.0) as u64,
        (_, Bool) => (wrap(from, x) != 0) as u64,
        (Float, Double) => db(ff(x) as f64),
        (Double, Float) => fb(demote(dd(x))),
        (Float, Int) => ff(x) as i32 as u32 as u64,
        (Float, Uint) => ff(x) as u32 as u64,
        (Float, Int64) => ff(x) as i64 as u64,
        (Float, Uint64) => ff(x) as u64,
        (Double, Int) => dd(x) as i32 as u32 as u64,
        (Double, Uint) => dd(x) as u32 as u64,
        (Double, Int64) => dd(x) as i64 as u64,
        (Double, Uint64) => dd(x) as u64,
        (Int, Float) => fb(x as u32 as i32 as f32),
        (Uint, Float) => fb(x as u32 as f32),
        (Int64, Float) => fb(x as i64 as f32),
        (Uint64, Float) => fb(x as f32),
        (Int, Double) => db(x as u32 as i32 as f64),
        (Uint, Double) => db(x as u32 as f64),
        (Int64, Double) => db(x as i64 as f64),
        (Uint64, Double) => db(x as f64),
        // Integer to integer: same width keeps the bits; narrower wraps; wider extends by the
        // source's signedness.
        _ if from.size() == to.size() => x,
        _ if from.size() > to.size() => x & 0xFFFF_FFFF,
        _ if from.is_signed() => x as u32 as i32 as i64 as u64,
        _ => x & 0xFFFF_FFFF,
    }
}

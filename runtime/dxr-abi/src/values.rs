//! Values in HLSL order ↔ buffer words: what run files give and dumps show (one number per
//! value, matrices row by row) against what shaders read (the element's word kinds: 64-bit
//! values in two words, padding, column-major matrices).

use crate::{ElemScalar, ElemShape};

/// One number of a run file or a dump: as a float, and exactly when it is an integer.
pub type Number = (f64, Option<i128>);

/// A buffer element's word kinds and the HLSL-order index of each value in memory order.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct WordKinds {
    /// The kind of each word ([`ElemShape::word_kinds`]).
    pub words: Vec<ElemScalar>,
    /// [`ElemShape::memory_order`].
    pub order: Vec<usize>,
}

impl WordKinds {
    /// The kinds of an element shape.
    pub fn of(shape: &ElemShape) -> WordKinds {
        WordKinds {
            words: shape.word_kinds(),
            order: shape.memory_order(),
        }
    }

    /// Numbers in HLSL order as element words: by the element's word kinds (padding filled
    /// with 0, 64-bit values in two words); with no kinds, one 32-bit word each.
    pub fn encode(&self, nums: &[Number]) -> Result<Vec<u32>, String> {
        let order = &self.order;
        let kinds = &self.words[..];
        if kinds.is_empty() {
            // Untyped words: integers as u32/i32 bits, other numbers as f32 bits.
            return nums
                .iter()
                .enumerate()
                .map(|(i, (f, n))| match n {
                    Some(n) if *n >= i32::MIN as i128 && *n <= u32::MAX as i128 => Ok(*n as u32),
                    Some(_) => Err(format!("value {i} ({f}) does not fit in 32 bits")),
                    None => Ok((*f as f32).to_bits()),
                })
                .collect();
        }
        // Values come in HLSL order; column-major matrices store them in another.
        if order.iter().enumerate().all(|(i, o)| i == *o) || order.is_empty() {
            return encode_elements(kinds, nums);
        }
        let mut mem = nums.to_vec();
        for (e, chunk) in nums.chunks(order.len()).enumerate() {
            if chunk.len() == order.len() {
                for (p, o) in order.iter().enumerate() {
                    mem[e * order.len() + p] = chunk[*o];
                }
            }
        }
        encode_elements(kinds, &mem)
    }
}

/// The words of one value of this kind: its bits from a number given as f64 (floats) or
/// i128 (integers, exact up to 64 bits). `None` when the number does not fit.
pub fn encode_value(k: ElemScalar, float: f64, int: Option<i128>) -> Option<Vec<u32>> {
    let fits = |lo: i128, hi: i128| int.filter(|i| (lo..=hi).contains(i));
    Some(match k {
        ElemScalar::Float => vec![(float as f32).to_bits()],
        ElemScalar::Double => {
            let b = float.to_bits();
            vec![b as u32, (b >> 32) as u32]
        }
        ElemScalar::Int64 | ElemScalar::Uint64 => {
            let i = fits(i64::MIN as i128, u64::MAX as i128)? as u64;
            vec![i as u32, (i >> 32) as u32]
        }
        ElemScalar::High | ElemScalar::Pad => vec![],
        _ => vec![fits(i32::MIN as i128, u32::MAX as i128)? as u32],
    })
}

/// Encodes numbers as the words of elements whose word kinds are `kinds`, one number per
/// value: padding words become 0 and take no number, a 64-bit value takes two words. The
/// numbers must fill whole elements.
pub fn encode_elements(kinds: &[ElemScalar], numbers: &[Number]) -> Result<Vec<u32>, String> {
    let per_elem = kinds
        .iter()
        .filter(|k| !matches!(k, ElemScalar::High | ElemScalar::Pad))
        .count();
    if per_elem == 0 {
        return Ok(Vec::new());
    }
    if !numbers.len().is_multiple_of(per_elem) {
        return Err(format!(
            "{} values do not make whole elements ({per_elem} values each)",
            numbers.len()
        ));
    }
    let mut out = Vec::new();
    let mut it = numbers.iter().enumerate();
    for _ in 0..numbers.len() / per_elem {
        for k in kinds {
            match k {
                ElemScalar::High => {}
                ElemScalar::Pad => out.push(0),
                k => {
                    let (i, (f, n)) = it.next().ok_or("values ran out")?;
                    let w = encode_value(*k, *f, *n)
                        .ok_or_else(|| format!("value {i} ({f}) does not fit a {}", k.hlsl()))?;
                    out.extend(w);
                }
            }
        }
    }
    Ok(out)
}

/// Buffer words of elements of `shape` as one number per value, in HLSL order (floats, signed
/// or unsigned integers; a 64-bit value from its two words; padding left out).
pub fn decode_numbers(shape: &ElemShape, words: &[u32]) -> Vec<f64> {
    use ElemScalar as K;
    let kinds = shape.word_kinds();
    let n = kinds.len().max(1);
    let mut out = Vec::new();
    for (i, w) in words.iter().enumerate() {
        let wide = || {
            let hi = words.get(i + 1).copied().unwrap_or(0) as u64;
            (hi << 32) | *w as u64
        };
        out.push(match kinds.get(i % n) {
            Some(K::Float) => f32::from_bits(*w) as f64,
            Some(K::Int) => *w as i32 as f64,
            Some(K::Double) => f64::from_bits(wide()),
            Some(K::Int64) => wide() as i64 as f64,
            Some(K::Uint64) => wide() as f64,
            Some(K::High | K::Pad) => continue,
            _ => *w as f64,
        });
    }
    // Column-major matrices: back to HLSL (row-by-row) order.
    let order = shape.memory_order();
    if order.iter().enumerate().any(|(i, o)| i != *o) && !order.is_empty() {
        for chunk in out.chunks_mut(order.len()) {
            if chunk.len() == order.len() {
                let mem = chunk.to_vec();
                for (p, o) in order.iter().enumerate() {
                    chunk[*o] = mem[p];
                }
            }
        }
    }
    out
}

//! Opacity micromaps (DXR 1.2): per-triangle opacity at micro-triangle detail. A triangle is
//! split into 4^N micro-triangles on a 2^N × 2^N barycentric grid, numbered along the "bird"
//! space-filling curve of the OC1 format (the order D3D12 and Vulkan define); each has one of
//! four states. The runtime asks a geometry's [`GeometryOmm`] for the state where a ray hit.

use std::sync::Arc;

/// `D3D12_RAYTRACING_OPACITY_MICROMAP_STATE`.
pub mod omm_state {
    /// The hit is ignored.
    pub const TRANSPARENT: u8 = 0;
    /// The hit commits without an any-hit shader.
    pub const OPAQUE: u8 = 1;
    /// 4-state: the any-hit shader decides; 2-state: transparent.
    pub const UNKNOWN_TRANSPARENT: u8 = 2;
    /// 4-state: the any-hit shader decides; 2-state: opaque.
    pub const UNKNOWN_OPAQUE: u8 = 3;
}

/// `D3D12_RAYTRACING_OPACITY_MICROMAP_SPECIAL_INDEX`: a triangle's whole-triangle state in
/// place of an index into the micromap array.
pub mod omm_special_index {
    /// Every micro-triangle transparent.
    pub const FULLY_TRANSPARENT: i32 = -1;
    /// Every micro-triangle opaque.
    pub const FULLY_OPAQUE: i32 = -2;
    /// Every micro-triangle unknown-transparent.
    pub const FULLY_UNKNOWN_TRANSPARENT: i32 = -3;
    /// Every micro-triangle unknown-opaque.
    pub const FULLY_UNKNOWN_OPAQUE: i32 = -4;
}

/// `D3D12_RAYTRACING_OPACITY_MICROMAP_FORMAT`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OmmFormat {
    /// `OC1_2_STATE`: one bit per micro-triangle (transparent or opaque).
    TwoState = 1,
    /// `OC1_4_STATE`: two bits per micro-triangle.
    FourState = 2,
}

/// `D3D12_RAYTRACING_OPACITY_MICROMAP_OC1_MAX_SUBDIVISION_LEVEL`.
pub const MAX_SUBDIVISION_LEVEL: u32 = 12;

/// One opacity micromap: its format, subdivision level and packed states (OC1: micro-triangle
/// `i` in bit `i` for 2 states, bits `2i, 2i+1` for 4 states, least significant first).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OpacityMicromap {
    format: OmmFormat,
    level: u32,
    bits: Vec<u8>,
}

impl OpacityMicromap {
    /// A micromap from one state per micro-triangle in curve order (`omm_state` values; a
    /// 2-state map takes only transparent and opaque).
    pub fn from_states(format: OmmFormat, level: u32, states: &[u8]) -> Result<Self, String> {
        if level > MAX_SUBDIVISION_LEVEL {
            return Err(format!(
                "subdivision level {level} is past the largest, {MAX_SUBDIVISION_LEVEL}"
            ));
        }
        let n = 1usize << (2 * level);
        if states.len() != n {
            return Err(format!(
                "a level-{level} micromap has {n} micro-triangles, but {} states are given",
                states.len()
            ));
        }
        let width = format as usize;
        let mut bits = vec![0u8; (n * width).div_ceil(8)];
        for (i, &s) in states.iter().enumerate() {
            let max = if format == OmmFormat::TwoState { 1 } else { 3 };
            if s > max {
                return Err(format!(
                    "micro-triangle {i}: state {s} is not a {}-state value (0 to {max})",
                    width * 2
                ));
            }
            let at = i * width;
            bits[at / 8] |= s << (at % 8);
        }
        Ok(OpacityMicromap {
            format,
            level,
            bits,
        })
    }

    /// Its format.
    pub fn format(&self) -> OmmFormat {
        self.format
    }

    /// Its subdivision level.
    pub fn level(&self) -> u32 {
        self.level
    }

    /// The state of micro-triangle `i` (a 2-state map's bit is transparent or opaque).
    pub fn state(&self, i: u32) -> u8 {
        let width = self.format as usize;
        let at = i as usize * width;
        (self.bits[at / 8] >> (at % 8)) & if width == 1 { 1 } else { 3 }
    }

    /// The state at barycentrics `bary` (`(u, v)`: the weights of vertices 1 and 2).
    pub fn state_at(&self, bary: [f32; 2]) -> u8 {
        self.state(micro_triangle_index(bary, self.level))
    }
}

/// A geometry's link to an opacity micromap array (`D3D12_RAYTRACING_GEOMETRY_OMM_LINKAGE_DESC`):
/// per triangle an index into `array` (plus `base`) or a special index; without `indices`,
/// triangle `i` takes entry `base + i`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GeometryOmm {
    /// The micromap array (shareable between geometries).
    pub array: Arc<Vec<OpacityMicromap>>,
    /// Per triangle: an array index or an `omm_special_index` value.
    pub indices: Option<Vec<i32>>,
    /// `OpacityMicromapBaseLocation`: added to every non-special index.
    pub base: u32,
}

impl GeometryOmm {
    /// Checks that each of `triangles` triangles names a micromap of the array.
    pub fn validate(&self, triangles: usize) -> Result<(), String> {
        if let Some(ix) = &self.indices {
            if ix.len() != triangles {
                return Err(format!(
                    "{} micromap indices for {triangles} triangles",
                    ix.len()
                ));
            }
        }
        for t in 0..triangles {
            let i = self.indices.as_ref().map_or(t as i64, |ix| ix[t] as i64);
            if i < -4 {
                return Err(format!(
                    "triangle {t}: micromap index {i} is neither an entry nor a special index (-1 to -4)"
                ));
            }
            if i >= 0 && (i + self.base as i64) as usize >= self.array.len() {
                return Err(format!(
                    "triangle {t}: micromap {} is past the array's {} entries",
                    i + self.base as i64,
                    self.array.len()
                ));
            }
        }
        Ok(())
    }

    /// The state where a ray hit triangle `primitive` at barycentrics `bary`.
    pub fn state(&self, primitive: u32, bary: [f32; 2]) -> u8 {
        let i = self
            .indices
            .as_ref()
            .map_or(primitive as i32, |ix| ix[primitive as usize]);
        match i {
            omm_special_index::FULLY_TRANSPARENT => omm_state::TRANSPARENT,
            omm_special_index::FULLY_OPAQUE => omm_state::OPAQUE,
            omm_special_index::FULLY_UNKNOWN_TRANSPARENT => omm_state::UNKNOWN_TRANSPARENT,
            omm_special_index::FULLY_UNKNOWN_OPAQUE => omm_state::UNKNOWN_OPAQUE,
            i => self.array[(i as u32 + self.base) as usize].state_at(bary),
        }
    }
}

/// Spreads the low 16 bits of `x` to the even bits.
fn spread(mut x: u32) -> u32 {
    x &= 0xFFFF;
    x = (x | (x << 8)) & 0x00FF_00FF;
    x = (x | (x << 4)) & 0x0F0F_0F0F;
    x = (x | (x << 2)) & 0x3333_3333;
    (x | (x << 1)) & 0x5555_5555
}

/// Each bit XORed with every bit above it, within 16 bits.
fn xor_from_above(mut x: u32) -> u32 {
    x &= 0xFFFF;
    x ^= x >> 1;
    x ^= x >> 2;
    x ^= x >> 4;
    x ^= x >> 8;
    x
}

/// The position along the bird curve of the micro-triangle at discrete barycentrics
/// `(u, v, w)` of a level-`level` subdivision, as the OC1 format numbers them: one bit pair
/// per level, the coarsest level most significant.
fn discrete_index(u: u32, v: u32, w: u32, level: u32) -> u32 {
    let mask = (1u32 << level) - 1;
    // Low bit of a pair: the middle (flipped) child or not (u and w agree). High bit: which
    // end of the parent's curve, from the turns taken at the levels above.
    let b0 = !(u ^ w) & mask;
    let t = (u ^ v) & b0;
    let f = xor_from_above(t) ^ u;
    let b1 = ((f & !b0) | t) & mask;
    spread(b0) | (spread(b1) << 1)
}

/// The index along the OC1 curve of the micro-triangle of a level-`level` micromap that holds
/// barycentrics `bary` (`(u, v)`; `w = 1 − u − v`). Points on an edge between micro-triangles
/// go to the one whose grid cell holds them (steps are floored and clamped to the grid).
pub fn micro_triangle_index(bary: [f32; 2], level: u32) -> u32 {
    if level == 0 {
        return 0;
    }
    let n = (1u32 << level) as f32;
    let last = (1u32 << level) - 1;
    let step = |x: f32| ((x * n).max(0.0) as u32).min(last);
    let (u, v) = (bary[0], bary[1]);
    discrete_index(step(u), step(v), step(1.0 - u - v), level)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A micro-triangle's grid vertices `(u, v)` in steps, and its centroid's barycentrics.
    type MicroTriangle = ([(u32, u32); 3], [f32; 2]);

    /// The micro-triangles of level `level`.
    fn micro_triangles(level: u32) -> Vec<MicroTriangle> {
        let n = 1u32 << level;
        let mut out = Vec::new();
        for i in 0..n {
            for j in 0..n - i {
                let up = [(i, j), (i + 1, j), (i, j + 1)];
                out.push(up);
                if i + j + 2 <= n {
                    out.push([(i + 1, j), (i, j + 1), (i + 1, j + 1)]);
                }
            }
        }
        out.into_iter()
            .map(|t| {
                let c = |k: usize| t.iter().map(|p| [p.0, p.1][k] as f32).sum::<f32>() / 3.0;
                (t, [c(0) / n as f32, c(1) / n as f32])
            })
            .collect()
    }

    /// Vulkan's definition of the order: the sub-triangle nearest vertex 0, the middle one,
    /// nearest vertex 1, nearest vertex 2 (vertex 0 has weight w = 1 − u − v).
    #[test]
    fn level_one_order() {
        assert_eq!(micro_triangle_index([0.1, 0.1], 1), 0);
        assert_eq!(micro_triangle_index([0.3, 0.3], 1), 1);
        assert_eq!(micro_triangle_index([0.8, 0.1], 1), 2);
        assert_eq!(micro_triangle_index([0.1, 0.8], 1), 3);
    }

    /// At every level the curve numbers each micro-triangle once; consecutive ones touch (the
    /// curve has no jumps); and it is hierarchical: a micro-triangle's index without its last
    /// bit pair is its parent's at the level above.
    #[test]
    fn the_curve_is_a_hierarchical_bijection() {
        for level in 0..=6 {
            let tris = micro_triangles(level);
            assert_eq!(tris.len(), 1 << (2 * level));
            let mut at = vec![None; tris.len()];
            for (t, c) in &tris {
                let i = micro_triangle_index(*c, level) as usize;
                assert!(at[i].is_none(), "level {level}: index {i} twice");
                at[i] = Some(*t);
            }
            for i in 1..at.len() {
                let (a, b) = (at[i - 1].unwrap(), at[i].unwrap());
                let shared = a.iter().filter(|p| b.contains(p)).count();
                assert!(shared >= 1, "level {level}: {} and {i} do not touch", i - 1);
            }
            if level > 0 {
                for (_, c) in &tris {
                    assert_eq!(
                        micro_triangle_index(*c, level) >> 2,
                        micro_triangle_index(*c, level - 1),
                        "level {level}: {c:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn states_pack_and_special_indices() {
        let four = OpacityMicromap::from_states(OmmFormat::FourState, 1, &[0, 2, 1, 3]).unwrap();
        assert_eq!(
            (0..4).map(|i| four.state(i)).collect::<Vec<_>>(),
            [0, 2, 1, 3]
        );
        let two = OpacityMicromap::from_states(OmmFormat::TwoState, 2, &[1; 16]).unwrap();
        assert!((0..16).all(|i| two.state(i) == 1));
        assert!(OpacityMicromap::from_states(OmmFormat::TwoState, 0, &[2]).is_err());
        assert!(OpacityMicromap::from_states(OmmFormat::FourState, 1, &[0; 3]).is_err());
        let g = GeometryOmm {
            array: Arc::new(vec![four]),
            indices: Some(vec![0, -1, -2, -3, -4]),
            base: 0,
        };
        g.validate(5).unwrap();
        assert_eq!(g.state(0, [0.8, 0.1]), omm_state::OPAQUE);
        assert_eq!(g.state(1, [0.8, 0.1]), omm_state::TRANSPARENT);
        assert_eq!(g.state(4, [0.8, 0.1]), omm_state::UNKNOWN_OPAQUE);
        assert!(GeometryOmm {
            indices: Some(vec![1]),
            ..g.clone()
        }
        .validate(1)
        .is_err());
        assert!(GeometryOmm {
            indices: Some(vec![-5]),
            ..g
        }
        .validate(1)
        .is_err());
    }
}

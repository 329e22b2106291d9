//! Texture sampling and `Gather`: address modes, filtering, cube faces.

use crate::host::host_fns;
use dxr_abi::{InvocationCtx, ResourceDesc};

/// The descriptors of a texture and a sampler slot.
///
/// # Safety
/// `ctx.resources` must cover both slots; slot −1 (a resource-array index out of range) is the
/// null descriptor in front of the array.
pub(crate) unsafe fn texture_and_sampler(
    ctx: &InvocationCtx,
    tex: u32,
    sampler: u32,
) -> (&ResourceDesc, &ResourceDesc) {
    unsafe {
        (
            &*ctx.resources.offset(tex as i32 as isize),
            &*ctx.resources.offset(sampler as i32 as isize),
        )
    }
}

host_fns! {
    /// `Texture2D.Gather*`: `channel` of the 2×2 texels bilinear filtering at (u, v) would blend
    /// (level 0, the sampler's address modes; border texels read 0), in D3D's order (u0, v1),
    /// (u1, v1), (u1, v0), (u0, v0). Missing components read 0, alpha 1.
    fn host_gather(ctx, _inv, tex: u32, sampler: u32, u: f32, v: f32, channel: u32, out: *mut u32)
        for Gather
    {
        // SAFETY: the slots are the library's own; `out` has room for four words.
        let (t, s) = unsafe { texture_and_sampler(ctx, tex, sampler) };
        let out = unsafe { std::slice::from_raw_parts_mut(out, 4) };
        let c = (channel as usize).min(3);
        let texels = match level0(t, s) {
            Some(l) => gather_quad(&l, u, v).map(|t| t[c].to_bits()),
            None => [0; 4],
        };
        out.copy_from_slice(&texels);
        0
    }
}

host_fns! {
    /// `Texture2D.SampleCmpLevelZero` (and `SampleCmpLevel`: textures have one level): each
    /// texel the sampler's filter reads passes (1) or fails (0) `compare <op> texel.r`, and the
    /// results are filtered (percentage-closer filtering with a linear filter).
    fn host_sample_cmp(ctx, inv, tex: u32, sampler: u32, u: f32, v: f32, compare: f32, out: *mut f32)
        for SampleCmp
    {
        // SAFETY: the slots are the library's own; `out` has room for one float.
        let (t, s) = unsafe { texture_and_sampler(ctx, tex, sampler) };
        let Some(op) = comparison(s) else {
            return inv.fail(no_comparison("SampleCmpLevelZero"));
        };
        let pass = |c: f32| op.passes(compare, c) as u32 as f32;
        let r = match level0(t, s) {
            None => pass(0.0),
            Some(l) => {
                let (fu, fv) = (u * l.w as f32, v * l.h as f32);
                if s.width == 0 {
                    pass(l.fetch(fu.floor() as i64, fv.floor() as i64)[0])
                } else {
                    let (x0, y0, ax, ay) = footprint(fu, fv);
                    let p = |x, y| pass(l.fetch(x, y)[0]);
                    let top = p(x0, y0) + ax * (p(x0 + 1, y0) - p(x0, y0));
                    let bottom = p(x0, y0 + 1) + ax * (p(x0 + 1, y0 + 1) - p(x0, y0 + 1));
                    top + ay * (bottom - top)
                }
            }
        };
        // SAFETY: generated code passes a result word.
        unsafe { *out = r };
        0
    }

    /// `Texture2D.GatherCmp*`: `compare <op> texel.channel` for the 2×2 texels of `Gather`, in
    /// its order, as 1.0 or 0.0.
    fn host_gather_cmp(ctx, inv, tex: u32, sampler: u32, u: f32, v: f32, channel: u32, compare: f32, out: *mut u32)
        for GatherCmp
    {
        // SAFETY: the slots are the library's own; `out` has room for four words.
        let (t, s) = unsafe { texture_and_sampler(ctx, tex, sampler) };
        let Some(op) = comparison(s) else {
            return inv.fail(no_comparison("GatherCmp"));
        };
        let out = unsafe { std::slice::from_raw_parts_mut(out, 4) };
        let c = (channel as usize).min(3);
        let pass = |v: f32| (op.passes(compare, v) as u32 as f32).to_bits();
        let texels = match level0(t, s) {
            Some(l) => gather_quad(&l, u, v).map(|t| pass(t[c])),
            None => [pass(0.0); 4],
        };
        out.copy_from_slice(&texels);
        0
    }
}

/// Level 0 of a 2D texture, read through a sampler's address modes.
struct Level0<'a> {
    texels: &'a [f32],
    comps: usize,
    w: i64,
    h: i64,
    modes: (u32, u32),
}

impl Level0<'_> {
    /// Texel (x, y) (see [`texel`]).
    fn fetch(&self, x: i64, y: i64) -> [f32; 4] {
        texel(
            self.texels,
            self.comps,
            0,
            (self.w, self.h),
            self.modes,
            x,
            y,
        )
    }
}

/// Level 0 of texture `t` with sampler `s`'s address modes; `None` when it has no texels.
fn level0<'a>(t: &'a ResourceDesc, s: &ResourceDesc) -> Option<Level0<'a>> {
    let (w, h) = (t.width as i64, t.height as i64);
    let comps = (t.stride / 4).clamp(1, 4) as usize;
    if w == 0 || h == 0 || t.data.is_null() {
        return None;
    }
    // SAFETY: the texture holds width × height texels of `comps` words on level 0.
    let texels =
        unsafe { std::slice::from_raw_parts(t.data as *const f32, (w * h) as usize * comps) };
    Some(Level0 {
        texels,
        comps,
        w,
        h,
        modes: (s.height, s.depth),
    })
}

/// The lower corner of the 2×2 texels linear filtering blends at texel-space (fu, fv) and the
/// weights of the upper neighbours (D3D11 §7.18.7: `floor(u·W − 0.5)` and the fraction).
fn footprint(fu: f32, fv: f32) -> (i64, i64, f32, f32) {
    let (x, y) = (fu - 0.5, fv - 0.5);
    let (x0, y0) = (x.floor(), y.floor());
    (x0 as i64, y0 as i64, x - x0, y - y0)
}

/// The four texels `Gather` returns at (u, v), in D3D's order (u0, v1), (u1, v1), (u1, v0),
/// (u0, v0).
fn gather_quad(l: &Level0, u: f32, v: f32) -> [[f32; 4]; 4] {
    let (x0, y0, _, _) = footprint(u * l.w as f32, v * l.h as f32);
    [
        l.fetch(x0, y0 + 1),
        l.fetch(x0 + 1, y0 + 1),
        l.fetch(x0 + 1, y0),
        l.fetch(x0, y0),
    ]
}

/// A comparison sampler's function (`stride` of its descriptor).
fn comparison(s: &ResourceDesc) -> Option<dxr_abi::Comparison> {
    (s.kind == dxr_abi::ResourceKind::Sampler as u32)
        .then(|| dxr_abi::Comparison::from_u32(s.stride))
        .flatten()
}

fn no_comparison(method: &str) -> String {
    format!("`{method}` with a sampler that has no comparison function: a SamplerComparisonState needs `comparison` in its run-file sampler (`less`, `less_equal`, …) or `Sampler::comparison`")
}

/// Applies an address mode to an integer texel coordinate; `None` is the border (black).
pub(crate) fn address(mode: u32, x: i64, n: i64) -> Option<i64> {
    match mode {
        0 => Some(x.rem_euclid(n)),
        1 => Some(x.clamp(0, n - 1)),
        2 => {
            let m = x.rem_euclid(2 * n);
            Some(if m >= n { 2 * n - 1 - m } else { m })
        }
        _ => (0..n).contains(&x).then_some(x),
    }
}

/// Texel (x, y) of the layer starting at texel `base`, through the address modes: missing
/// components read (0, 0, 0, 1), border texels all 0. Words are copied as they are, so integer
/// texels keep their bits.
pub(crate) fn texel(
    texels: &[f32],
    comps: usize,
    base: usize,
    (w, h): (i64, i64),
    (mode_u, mode_v): (u32, u32),
    x: i64,
    y: i64,
) -> [f32; 4] {
    match (address(mode_u, x, w), address(mode_v, y, h)) {
        (Some(x), Some(y)) => {
            let mut c = [0.0, 0.0, 0.0, 1.0];
            let i = (base + (y * w + x) as usize) * comps;
            c[..comps].copy_from_slice(&texels[i..i + comps]);
            c
        }
        _ => [0.0; 4],
    }
}

/// Samples layer `layer` of a texture at `(u, v)` on level 0 (D3D11 §7.18.7: point picks
/// `floor(u·W)`, linear blends `floor(u·W − 0.5)` and its neighbour by the fraction), with the
/// sampler's filter and the given address modes. Missing components read (0, 0, 0, 1).
pub(crate) fn sample_layer(
    t: &ResourceDesc,
    linear: bool,
    (mode_u, mode_v): (u32, u32),
    layer: i64,
    u: f32,
    v: f32,
) -> [f32; 4] {
    let (w, h, d) = (t.width as i64, t.height as i64, t.depth.max(1) as i64);
    let comps = (t.stride / 4).clamp(1, 4) as usize;
    if w == 0 || h == 0 || t.data.is_null() || !(0..d).contains(&layer) {
        return [0.0, 0.0, 0.0, 1.0];
    }
    // SAFETY: the texture holds width × height × depth texels of `comps` words.
    let texels =
        unsafe { std::slice::from_raw_parts(t.data as *const f32, (w * h * d) as usize * comps) };
    let base = (layer * w * h) as usize;
    let fetch = |x: i64, y: i64| texel(texels, comps, base, (w, h), (mode_u, mode_v), x, y);
    let (fu, fv) = (u * w as f32, v * h as f32);
    if !linear {
        return fetch(fu.floor() as i64, fv.floor() as i64);
    }
    let (x0, y0, ax, ay) = footprint(fu, fv);
    let (c00, c10, c01, c11) = (
        fetch(x0, y0),
        fetch(x0 + 1, y0),
        fetch(x0, y0 + 1),
        fetch(x0 + 1, y0 + 1),
    );
    let mut out = [0.0; 4];
    for i in 0..4 {
        let top = c00[i] + ax * (c10[i] - c00[i]);
        let bottom = c01[i] + ax * (c11[i] - c01[i]);
        out[i] = top + ay * (bottom - top);
    }
    out
}

host_fns! {
    /// `Texture2D.SampleLevel` on level 0.
    fn host_sample(ctx, _inv, tex: u32, sampler: u32, u: f32, v: f32, _lod: f32, out: *mut f32)
        for Sample
    {
        // SAFETY: generated code passes its ctx, whose descriptor array covers every slot the
        // library declares, and room for four floats.
        // SAFETY: the slots are the library's own.
        let (t, s) = unsafe { texture_and_sampler(ctx, tex, sampler) };
        let out = unsafe { std::slice::from_raw_parts_mut(out, 4) };
        out.copy_from_slice(&sample_layer(t, s.width != 0, (s.height, s.depth), 0, u, v));
        0
    }
}

/// The face of a cube map a direction points at, and its (u, v) there (D3D's cube layout:
/// faces +X, −X, +Y, −Y, +Z, −Z).
pub(crate) fn cube_face(d: [f32; 3]) -> (i64, f32, f32) {
    let [x, y, z] = d;
    let (ax, ay, az) = (x.abs(), y.abs(), z.abs());
    let (face, sc, tc, ma) = if ax >= ay && ax >= az {
        if x >= 0.0 {
            (0, -z, -y, ax)
        } else {
            (1, z, -y, ax)
        }
    } else if ay >= az {
        if y >= 0.0 {
            (2, x, z, ay)
        } else {
            (3, x, -z, ay)
        }
    } else if z >= 0.0 {
        (4, x, -y, az)
    } else {
        (5, -x, -y, az)
    };
    let ma = if ma > 0.0 { ma } else { 1.0 };
    (face, (sc / ma + 1.0) * 0.5, (tc / ma + 1.0) * 0.5)
}

host_fns! {
    /// `SampleLevel` on a 1D, 2D-array, 3D or cube texture ([`dxr_abi::TextureShape`] as `u32`),
    /// level 0. Array slices are `round(w)` clamped to the array; 3D textures filter between
    /// slices too, with the u address mode ([policy]: samplers have no w mode); cube faces are
    /// sampled with clamped edges ([policy]: no filtering across faces).
    fn host_sample_layers(ctx, _inv, tex: u32, sampler: u32, shape: u32, coords: *const f32, _lod: f32, out: *mut f32)
        for SampleLayers
    {
        // SAFETY: as for `host_sample`; `coords` points at four floats.
        // SAFETY: the slots are the library's own.
        let (t, s) = unsafe { texture_and_sampler(ctx, tex, sampler) };
        let c = unsafe { std::slice::from_raw_parts(coords, 4) };
        let out = unsafe { std::slice::from_raw_parts_mut(out, 4) };
        let linear = s.width != 0;
        let modes = (s.height, s.depth);
        let r = match shape {
            0 => sample_layer(t, linear, modes, 0, c[0], 0.5),
            1 => {
                let layer = (c[2].round() as i64).clamp(0, t.depth.max(1) as i64 - 1);
                sample_layer(t, linear, modes, layer, c[0], c[1])
            }
            2 => {
                let d = t.depth.max(1) as i64;
                let fz = c[2] * d as f32;
                let slice = |z: i64| address(s.height, z, d).unwrap_or(-1);
                if !linear {
                    sample_layer(t, false, modes, slice(fz.floor() as i64), c[0], c[1])
                } else {
                    let z = fz - 0.5;
                    let z0 = z.floor();
                    let a = z - z0;
                    let lo = sample_layer(t, true, modes, slice(z0 as i64), c[0], c[1]);
                    let hi = sample_layer(t, true, modes, slice(z0 as i64 + 1), c[0], c[1]);
                    std::array::from_fn(|i| lo[i] + a * (hi[i] - lo[i]))
                }
            }
            4 => {
                let layer = (c[1].round() as i64).clamp(0, t.depth.max(1) as i64 - 1);
                sample_layer(t, linear, modes, layer, c[0], 0.5)
            }
            _ => {
                // A cube, or cube `round(c[3])` of an array.
                let cubes = (t.depth / 6).max(1) as i64;
                let cube = if shape == 5 {
                    (c[3].round() as i64).clamp(0, cubes - 1)
                } else {
                    0
                };
                let (face, u, v) = cube_face([c[0], c[1], c[2]]);
                sample_layer(t, linear, (1, 1), cube * 6 + face, u, v)
            }
        };
        out.copy_from_slice(&r);
        0
    }
}

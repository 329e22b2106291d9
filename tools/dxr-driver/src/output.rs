//! Outputs: images (PNG, EXR), buffer dumps (JSON, binary), golden-image comparison.

use super::*;

/// A writable buffer's contents after a dispatch.
#[derive(Clone, Debug)]
pub struct BufferDump {
    /// The binding name.
    pub name: String,
    /// The words, element after element.
    pub words: Vec<u32>,
    /// The element's structure.
    pub shape: dxr_abi::ElemShape,
}

impl BufferDump {
    /// Every value as a number of its scalar kind (floats, signed or unsigned integers; a
    /// 64-bit value from its two words; padding left out).
    pub fn numbers(&self) -> Vec<f64> {
        dxr_abi::decode_numbers(&self.shape, &self.words)
    }

    /// The buffer as JSON: an array of elements, each a number, an array (vectors, matrix
    /// rows, arrays) or an object (structs).
    pub fn to_json(&self) -> serde_json::Value {
        let n = self.shape.words().max(1);
        let elems = self
            .words
            .chunks(n)
            .map(|c| {
                let mut it = c.iter().copied();
                json_value(&self.shape, &mut it)
            })
            .collect();
        serde_json::Value::Array(elems)
    }
}

/// One value of kind `k` from the next word (two for 64-bit kinds).
pub(super) fn json_scalar(
    k: dxr_runtime::ElemScalar,
    words: &mut impl Iterator<Item = u32>,
) -> serde_json::Value {
    use dxr_runtime::ElemScalar as K;
    let lo = words.next().unwrap_or(0);
    let mut wide = || ((words.next().unwrap_or(0) as u64) << 32) | lo as u64;
    // JSON has no NaN or infinity: those become strings.
    let float = |f: f64| {
        if f.is_finite() {
            serde_json::json!(f)
        } else {
            serde_json::json!(f.to_string())
        }
    };
    match k {
        K::Float => {
            let f = f32::from_bits(lo);
            if f.is_finite() {
                serde_json::json!(f)
            } else {
                serde_json::json!(f.to_string())
            }
        }
        K::Int => serde_json::json!(lo as i32),
        K::Bool => serde_json::json!(lo != 0),
        K::Double => float(f64::from_bits(wide())),
        K::Int64 => serde_json::json!(wide() as i64),
        K::Uint64 => serde_json::json!(wide()),
        _ => serde_json::json!(lo),
    }
}

pub(super) fn json_value(
    s: &dxr_abi::ElemShape,
    words: &mut impl Iterator<Item = u32>,
) -> serde_json::Value {
    use dxr_abi::ElemShape as S;
    match s {
        S::Scalar(k) => json_scalar(*k, words),
        S::Vector(k, n) => (0..*n).map(|_| json_scalar(*k, words)).collect(),
        S::Matrix(k, r, c) => (0..*r)
            .map(|_| {
                (0..*c)
                    .map(|_| json_scalar(*k, words))
                    .collect::<serde_json::Value>()
            })
            .collect(),
        S::MatrixColumns(k, r, c) => {
            // Stored column by column, shown row by row.
            let (r, c) = (*r as usize, *c as usize);
            let cols: Vec<serde_json::Value> = (0..r * c).map(|_| json_scalar(*k, words)).collect();
            (0..r)
                .map(|i| {
                    (0..c)
                        .map(|j| cols[j * r + i].clone())
                        .collect::<serde_json::Value>()
                })
                .collect()
        }
        S::Array(e, n) => (0..*n).map(|_| json_value(e, words)).collect(),
        S::Struct(f) => {
            let mut obj = serde_json::Map::new();
            for (name, s) in f {
                let v = json_value(s, words);
                if !matches!(s, S::Pad(_)) {
                    obj.insert(name.clone(), v);
                }
            }
            serde_json::Value::Object(obj)
        }
        S::Pad(n) => {
            for _ in 0..*n {
                words.next();
            }
            serde_json::Value::Null
        }
    }
}

/// The sRGB transfer function for a linear value in [0, 1].
pub fn srgb_encode(x: f32) -> u8 {
    let x = if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) };
    let s = if x <= 0.003_130_8 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0 + 0.5) as u8
}

/// [`srgb_encode`] by table: `steps[k]` is the least value in [0, 1] that encodes to more
/// than `k`, found by bisection over the f32 bit patterns (which order the non-negative floats
/// as their values), so the code of `x` is the number of steps at or below it. Exact wherever
/// the reference does not decrease (`encoding_by_steps_is_the_reference` checks).
fn srgb_steps() -> &'static [f32; 255] {
    static STEPS: std::sync::OnceLock<[f32; 255]> = std::sync::OnceLock::new();
    STEPS.get_or_init(|| {
        std::array::from_fn(|k| {
            let (mut lo, mut hi) = (0u32, 1.0f32.to_bits());
            // The least bit pattern in (lo, hi] whose code exceeds k (1.0 encodes to 255).
            while hi - lo > 1 {
                let mid = lo + (hi - lo) / 2;
                if srgb_encode(f32::from_bits(mid)) as usize > k {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            f32::from_bits(hi)
        })
    })
}

/// [`srgb_encode`] through [`srgb_steps`]: eight comparisons instead of a `powf`.
fn srgb_encode_fast(steps: &[f32; 255], x: f32) -> u8 {
    let x = if x.is_nan() { 0.0 } else { x };
    // A branch-free binary search over the 255 steps (padded to 256 with +∞).
    let mut k = 0usize;
    let mut half = 128;
    while half > 0 {
        let probe = k + half - 1;
        if probe < 255 && steps[probe] <= x {
            k += half;
        }
        half /= 2;
    }
    k as u8
}

/// A texel's linear RGBA as the image writers read it: one component is grey, missing colour
/// components are 0, a missing alpha is 1.
fn linear_rgba(t: &Texture, c: &[u32]) -> [f32; 4] {
    let get = |i: usize, d: f32| c.get(i).map_or(d, |&w| t.word_f32(w));
    if c.len() == 1 {
        let v = get(0, 0.0);
        [v, v, v, 1.0]
    } else {
        [get(0, 0.0), get(1, 0.0), get(2, 0.0), get(3, 1.0)]
    }
}

/// Fills an image's samples (4 a texel, in `t`'s row order) with `f` of each texel's
/// [`linear_rgba`], reading `t`'s words in place, rows on the rayon pool.
fn fill_rows<T: Copy + Send>(t: &Texture, out: &mut [T], f: impl Fn([f32; 4]) -> [T; 4] + Sync) {
    use rayon::prelude::*;
    let (w, n) = (t.width as usize, t.texel.components as usize);
    if w == 0 || n == 0 {
        return;
    }
    let rows = t.data[..w * n * t.height as usize].par_chunks(w * n);
    out.par_chunks_mut(w * 4).zip(rows).for_each(|(out, row)| {
        for (px, c) in out.chunks_exact_mut(4).zip(row.chunks_exact(n)) {
            px.copy_from_slice(&f(linear_rgba(t, c)));
        }
    });
}

/// Converts a float texture (1 to 4 components of linear colour) to 8-bit sRGB RGBA.
pub fn to_rgba8(t: &Texture) -> image::RgbaImage {
    let steps = srgb_steps();
    let mut img = image::RgbaImage::new(t.width, t.height);
    fill_rows(t, &mut img, |[r, g, b, a]| {
        [
            srgb_encode_fast(steps, r),
            srgb_encode_fast(steps, g),
            srgb_encode_fast(steps, b),
            (a.clamp(0.0, 1.0) * 255.0 + 0.5) as u8,
        ]
    });
    img
}

/// Writes a float texture as linear RGBA32F OpenEXR.
pub fn write_exr(t: &Texture, path: &Path) -> Result<(), RunError> {
    let mut o = Outputs::default();
    o.staged(path, |tmp| {
        save(&exr_image(t), tmp, image::ImageFormat::OpenExr)
    })?;
    o.commit()
}

fn save<P, C>(
    img: &image::ImageBuffer<P, C>,
    tmp: &Path,
    format: image::ImageFormat,
) -> std::io::Result<()>
where
    P: image::Pixel + image::PixelWithColorType,
    [P::Subpixel]: image::EncodableLayout,
    C: std::ops::Deref<Target = [P::Subpixel]>,
{
    img.save_with_format(tmp, format)
        .map_err(std::io::Error::other)
}

fn exr_image(t: &Texture) -> image::Rgba32FImage {
    let mut img = image::Rgba32FImage::new(t.width, t.height);
    fill_rows(t, &mut img, |px| px);
    img
}

/// The image formats [`write_image`] writes, named by the file's extension in any case.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageKind {
    /// `.png`: 8-bit sRGB.
    Png,
    /// `.exr`: linear RGBA32F.
    Exr,
}

/// The format an output path names, or an error listing the supported ones (checked before a
/// run, so a wrong name costs nothing and touches no file).
pub fn image_kind(path: &Path) -> Result<ImageKind, RunError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("png") => Ok(ImageKind::Png),
        Some("exr") => Ok(ImageKind::Exr),
        other => Err(RunError::Usage(format!(
            "{}: {}; images are written as .png (8-bit sRGB) or .exr (linear float)",
            path.display(),
            match other {
                Some(e) => format!("`.{e}` is not an image format dxr-run writes"),
                None => "no file extension".to_string(),
            }
        ))),
    }
}

/// Writes the image in the format the extension names (.png or .exr, any case).
pub fn write_image(t: &Texture, path: &Path) -> Result<(), RunError> {
    let mut o = Outputs::default();
    o.image(t, path)?;
    o.commit()
}

/// A temporary name beside `path` (same directory, so the rename is atomic).
fn temp_beside(path: &Path) -> std::path::PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

fn ensure_parent(path: &Path) -> Result<(), RunError> {
    if let Some(dir) = path.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir).map_err(|e| RunError::Io(dir.to_path_buf(), e))?;
        }
    }
    Ok(())
}

/// A run's output files, written to temporary files and renamed into place together by
/// [`Outputs::commit`] once everything succeeded; dropped uncommitted, it removes them.
#[derive(Debug, Default)]
pub struct Outputs {
    pending: Vec<(std::path::PathBuf, std::path::PathBuf)>,
}

impl Outputs {
    /// Stages an image (its format from the extension).
    pub fn image(&mut self, t: &Texture, path: &Path) -> Result<(), RunError> {
        match image_kind(path)? {
            ImageKind::Png => self.rgba8(&to_rgba8(t), path),
            ImageKind::Exr => self.staged(path, |tmp| {
                save(&exr_image(t), tmp, image::ImageFormat::OpenExr)
            }),
        }
    }

    /// Stages an 8-bit RGBA image as PNG (a render, or a comparison's difference image).
    pub fn rgba8(&mut self, img: &image::RgbaImage, path: &Path) -> Result<(), RunError> {
        self.staged(path, |tmp| save(img, tmp, image::ImageFormat::Png))
    }

    /// Stages a file of `bytes`.
    pub fn bytes(&mut self, bytes: &[u8], path: &Path) -> Result<(), RunError> {
        self.staged(path, |tmp| std::fs::write(tmp, bytes))
    }

    /// Stages a buffer dump (see [`write_buffer`]).
    pub fn buffer(&mut self, b: &BufferDump, path: &Path) -> Result<(), RunError> {
        self.staged(path, |tmp| std::fs::write(tmp, buffer_bytes(b, path)))
    }

    /// Writes a file through `write` to a temporary name beside `path`, renamed at
    /// [`Outputs::commit`]; a failed write leaves nothing behind.
    fn staged(
        &mut self,
        path: &Path,
        write: impl FnOnce(&Path) -> std::io::Result<()>,
    ) -> Result<(), RunError> {
        ensure_parent(path)?;
        let tmp = temp_beside(path);
        match write(&tmp) {
            Ok(()) => {
                self.pending.push((tmp, path.to_path_buf()));
                Ok(())
            }
            Err(e) => {
                let _ = std::fs::remove_file(&tmp);
                Err(RunError::Io(path.to_path_buf(), e))
            }
        }
    }

    /// Renames every staged file into place.
    pub fn commit(mut self) -> Result<(), RunError> {
        for (tmp, path) in std::mem::take(&mut self.pending) {
            std::fs::rename(&tmp, &path).map_err(|e| RunError::Io(path.clone(), e))?;
        }
        Ok(())
    }
}

impl Drop for Outputs {
    fn drop(&mut self) {
        for (tmp, _) in &self.pending {
            let _ = std::fs::remove_file(tmp);
        }
    }
}

/// The result of comparing a render with a golden image.
#[derive(Debug)]
pub struct Comparison {
    /// Pixels where some channel differs by more than the tolerance.
    pub differing: u64,
    /// The largest channel difference (0–255).
    pub max_diff: u8,
    /// Where it is.
    pub at: (u32, u32),
    /// The difference image (|a − b| × 8, alpha opaque).
    pub diff: image::RgbaImage,
}

/// Compares the 8-bit sRGB encoding of a render with a golden PNG. `tolerance` is in 0–255
/// steps per channel.
pub fn compare(t: &Texture, golden: &Path, tolerance: u8) -> Result<Comparison, RunError> {
    let ours = to_rgba8(t);
    let theirs = image::open(golden)
        .map_err(|e| RunError::Io(golden.to_path_buf(), std::io::Error::other(e.to_string())))?
        .to_rgba8();
    if ours.dimensions() != theirs.dimensions() {
        return Err(RunError::RunFile(format!(
            "{}: the golden image is {}×{}, the render {}×{}",
            golden.display(),
            theirs.width(),
            theirs.height(),
            ours.width(),
            ours.height()
        )));
    }
    let mut diff = image::RgbaImage::new(ours.width(), ours.height());
    let (mut differing, mut max_diff, mut at) = (0u64, 0u8, (0, 0));
    for (x, y, a) in ours.enumerate_pixels() {
        let b = theirs.get_pixel(x, y);
        let d: Vec<u8> = (0..4).map(|i| a.0[i].abs_diff(b.0[i])).collect();
        let m = *d.iter().max().unwrap_or(&0);
        if m > tolerance {
            differing += 1;
        }
        if m > max_diff {
            max_diff = m;
            at = (x, y);
        }
        diff.put_pixel(
            x,
            y,
            image::Rgba([
                d[0].saturating_mul(8),
                d[1].saturating_mul(8),
                d[2].saturating_mul(8),
                255,
            ]),
        );
    }
    Ok(Comparison {
        differing,
        max_diff,
        at,
        diff,
    })
}

/// Writes a buffer dump: `.json` as structured JSON ([`BufferDump::to_json`]), anything else
/// as the raw little-endian words.
pub fn write_buffer(b: &BufferDump, path: &Path) -> Result<(), RunError> {
    let mut o = Outputs::default();
    o.buffer(b, path)?;
    o.commit()
}

fn buffer_bytes(b: &BufferDump, path: &Path) -> Vec<u8> {
    let json = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("json"));
    if json {
        format!("{}\n", b.to_json()).into_bytes()
    } else {
        b.words.iter().flat_map(|w| w.to_le_bytes()).collect()
    }
}

/// Writes a texture as an sRGB PNG.
pub fn write_png(t: &Texture, path: &Path) -> Result<(), RunError> {
    let mut o = Outputs::default();
    o.rgba8(&to_rgba8(t), path)?;
    o.commit()
}

#[cfg(test)]
mod tests {
    use super::*;
    use dxr_abi::{ElemScalar, ElemType};

    /// The table gives the reference's code on a sweep of every 251st float in [0, 1], on
    /// both sides of every step, and on values outside [0, 1].
    #[test]
    fn encoding_by_steps_is_the_reference() {
        let steps = srgb_steps();
        let check = |x: f32| assert_eq!(srgb_encode_fast(steps, x), srgb_encode(x), "{x:e}");
        for bits in (0..=1.0f32.to_bits()).step_by(251) {
            check(f32::from_bits(bits));
        }
        for &s in steps {
            for bits in s.to_bits() - 2..=s.to_bits() + 2 {
                check(f32::from_bits(bits));
            }
        }
        for x in [
            -0.0,
            -1e-30,
            -1.0,
            1.0,
            1.5,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
        ] {
            check(x);
        }
        assert!(steps.windows(2).all(|w| w[0] < w[1]), "one step per code");
    }

    /// Every texel form converts as the reference does texel by texel, to PNG and to EXR: 1 to 4
    /// float components (grey, missing blue, missing alpha), and integer texels.
    #[test]
    fn textures_convert_texel_by_texel() {
        let mut state = 7u32;
        let mut word = |scalar: ElemScalar| {
            state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            match scalar {
                // Values around [0, 1], NaNs and infinities among them.
                ElemScalar::Float => match state % 16 {
                    0 => f32::NAN.to_bits(),
                    1 => f32::INFINITY.to_bits(),
                    _ => ((state >> 8) as f32 / (1 << 23) as f32 - 0.25).to_bits(),
                },
                _ => state % 3,
            }
        };
        for scalar in [ElemScalar::Float, ElemScalar::Int, ElemScalar::Uint] {
            for components in 1..=4u8 {
                let mut t = Texture::new(37, 5, ElemType { scalar, components });
                for w in &mut t.data {
                    *w = word(scalar);
                }
                let img = to_rgba8(&t);
                let exr = exr_image(&t);
                for (x, y, px) in img.enumerate_pixels() {
                    let c = t.texel_f32(x, y);
                    let get = |i: usize, d: f32| c.get(i).copied().unwrap_or(d);
                    let (r, g, b) = if c.len() == 1 {
                        (c[0], c[0], c[0])
                    } else {
                        (get(0, 0.0), get(1, 0.0), get(2, 0.0))
                    };
                    let linear = [r, g, b, get(3, 1.0)].map(f32::to_bits);
                    assert_eq!(
                        exr.get_pixel(x, y).0.map(f32::to_bits),
                        linear,
                        "EXR at ({x}, {y})"
                    );
                    let a = (get(3, 1.0).clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
                    let want = [srgb_encode(r), srgb_encode(g), srgb_encode(b), a];
                    assert_eq!(px.0, want, "{scalar:?}×{components} at ({x}, {y})");
                }
            }
        }
    }
}

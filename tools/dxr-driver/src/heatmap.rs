//! Heatmaps: what the pipeline did per pixel (BVH nodes visited, triangle tests, any-hit
//! invocations, recursion depth, shader time) as a false-colour image with its scale drawn
//! underneath, from the per-thread counts of [`dxr_runtime::Heat`].

use dxr_runtime::Heat;

/// What a heatmap shows per pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HeatmapKind {
    /// BVH nodes of bottom-level structures whose children were tested.
    Nodes,
    /// Ray-triangle tests.
    Triangles,
    /// Any-hit shader invocations.
    AnyHit,
    /// The deepest TraceRay recursion level reached.
    Depth,
    /// Wall time of the pixel's ray-generation (or compute) invocation, in microseconds.
    Time,
}

impl HeatmapKind {
    /// Every kind, in the order the command line lists them.
    pub const ALL: [HeatmapKind; 5] = [
        HeatmapKind::Nodes,
        HeatmapKind::Triangles,
        HeatmapKind::AnyHit,
        HeatmapKind::Depth,
        HeatmapKind::Time,
    ];

    /// The command line's name.
    pub fn name(self) -> &'static str {
        match self {
            HeatmapKind::Nodes => "nodes",
            HeatmapKind::Triangles => "triangles",
            HeatmapKind::AnyHit => "anyhit",
            HeatmapKind::Depth => "depth",
            HeatmapKind::Time => "time",
        }
    }

    /// Parses [`HeatmapKind::name`].
    pub fn from_name(s: &str) -> Option<HeatmapKind> {
        HeatmapKind::ALL.into_iter().find(|k| k.name() == s)
    }

    /// What one value counts, for the legend printed beside the image.
    pub fn unit(self) -> &'static str {
        match self {
            HeatmapKind::Nodes => "BVH nodes",
            HeatmapKind::Triangles => "triangle tests",
            HeatmapKind::AnyHit => "any-hit invocations",
            HeatmapKind::Depth => "recursion levels",
            HeatmapKind::Time => "µs",
        }
    }

    fn value(self, h: &Heat) -> f64 {
        match self {
            HeatmapKind::Nodes => h.nodes as f64,
            HeatmapKind::Triangles => h.triangles as f64,
            HeatmapKind::AnyHit => h.any_hit as f64,
            HeatmapKind::Depth => h.depth as f64,
            HeatmapKind::Time => h.time.as_secs_f64() * 1e6,
        }
    }
}

/// One value per pixel of the launch grid's first slice (z = 0), row by row.
#[derive(Clone, Debug, PartialEq)]
pub struct Heatmap {
    /// What the values count.
    pub kind: HeatmapKind,
    /// Pixels per row.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// `width × height` values.
    pub values: Vec<f64>,
    /// The smallest value.
    pub min: f64,
    /// The largest value.
    pub max: f64,
}

impl Heatmap {
    /// The heatmap of the threads `heat` (linear order, x fastest) of a `width × height`
    /// grid's first slice.
    pub fn new(kind: HeatmapKind, heat: &[Heat], width: u32, height: u32) -> Heatmap {
        let n = (width as usize * height as usize).min(heat.len());
        let values: Vec<f64> = heat[..n].iter().map(|h| kind.value(h)).collect();
        let min = values.iter().copied().fold(f64::INFINITY, f64::min);
        let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Heatmap {
            kind,
            width,
            height,
            values,
            min: if min.is_finite() { min } else { 0.0 },
            max: if max.is_finite() { max } else { 0.0 },
        }
    }

    /// The value at pixel (x, y).
    pub fn at(&self, x: u32, y: u32) -> f64 {
        self.values[(y * self.width + x) as usize]
    }

    /// The false-colour image: each pixel's value from `min` (dark blue) to `max` (yellow),
    /// with the colour bar underneath, `min` written at its left end and `max` at its right.
    pub fn image(&self) -> image::RgbaImage {
        let w = self.width.max(1);
        let scale = if w >= 256 { 2 } else { 1 };
        let text_h = 5 * scale;
        let bar_h = 4 * scale + 4;
        let legend = 2 + bar_h + 2 + text_h + 2;
        let mut img = image::RgbaImage::from_pixel(w, self.height + legend, [0, 0, 0, 255].into());
        let span = self.max - self.min;
        let norm = |v: f64| {
            if span > 0.0 {
                ((v - self.min) / span) as f32
            } else {
                0.0
            }
        };
        for y in 0..self.height {
            for x in 0..self.width {
                img.put_pixel(x, y, colour(norm(self.at(x, y))).into());
            }
        }
        let y0 = self.height + 2;
        for x in 0..w {
            let c = colour(x as f32 / (w - 1).max(1) as f32);
            for y in y0..y0 + bar_h {
                img.put_pixel(x, y, c.into());
            }
        }
        let ty = y0 + bar_h + 2;
        let (lo, hi) = (self.label(self.min), self.label(self.max));
        draw_text(&mut img, &lo, 1, ty, scale);
        let hi_w = text_width(&hi, scale);
        if hi_w + text_width(&lo, scale) + 4 * scale <= w {
            draw_text(&mut img, &hi, w.saturating_sub(hi_w + 1), ty, scale);
        }
        img
    }

    fn label(&self, v: f64) -> String {
        match self.kind {
            HeatmapKind::Time => format!("{v:.1}"),
            _ => format!("{v:.0}"),
        }
    }
}

/// A perceptually ordered scale from dark blue through teal and green to yellow (viridis's
/// stops, linearly interpolated).
fn colour(t: f32) -> [u8; 4] {
    const STOPS: [[f32; 3]; 5] = [
        [68.0, 1.0, 84.0],
        [59.0, 82.0, 139.0],
        [33.0, 145.0, 140.0],
        [94.0, 201.0, 98.0],
        [253.0, 231.0, 37.0],
    ];
    let t = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f32;
    let i = (t as usize).min(STOPS.len() - 2);
    let f = t - i as f32;
    let c = |k: usize| (STOPS[i][k] + (STOPS[i + 1][k] - STOPS[i][k]) * f).round() as u8;
    [c(0), c(1), c(2), 255]
}

/// 3×5 glyphs for the legend's numbers: rows top to bottom, bit 2 the left column.
fn glyph(c: char) -> Option<[u8; 5]> {
    Some(match c {
        '0' => [7, 5, 5, 5, 7],
        '1' => [2, 6, 2, 2, 7],
        '2' => [7, 1, 7, 4, 7],
        '3' => [7, 1, 7, 1, 7],
        '4' => [5, 5, 7, 1, 1],
        '5' => [7, 4, 7, 1, 7],
        '6' => [7, 4, 7, 5, 7],
        '7' => [7, 1, 1, 1, 1],
        '8' => [7, 5, 7, 5, 7],
        '9' => [7, 5, 7, 1, 7],
        '.' => [0, 0, 0, 0, 2],
        '-' => [0, 0, 7, 0, 0],
        _ => return None,
    })
}

fn text_width(s: &str, scale: u32) -> u32 {
    (s.chars().count() as u32 * 4).saturating_sub(1) * scale
}

fn draw_text(img: &mut image::RgbaImage, s: &str, x0: u32, y0: u32, scale: u32) {
    for (i, ch) in s.chars().enumerate() {
        let Some(g) = glyph(ch) else { continue };
        for (row, bits) in g.iter().enumerate() {
            for col in 0..3 {
                if bits & (4 >> col) == 0 {
                    continue;
                }
                for dy in 0..scale {
                    for dx in 0..scale {
                        let x = x0 + (i as u32 * 4 + col) * scale + dx;
                        let y = y0 + row as u32 * scale + dy;
                        if x < img.width() && y < img.height() {
                            img.put_pixel(x, y, [255, 255, 255, 255].into());
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scale_runs_from_its_first_stop_to_its_last() {
        assert_eq!(colour(0.0), [68, 1, 84, 255]);
        assert_eq!(colour(1.0), [253, 231, 37, 255]);
        assert_eq!(colour(0.5), [33, 145, 140, 255]);
    }

    #[test]
    fn the_legend_sits_under_the_image_with_both_ends_labelled() {
        let heat: Vec<Heat> = (0..64)
            .map(|i| Heat {
                nodes: i,
                ..Heat::default()
            })
            .collect();
        let h = Heatmap::new(HeatmapKind::Nodes, &heat, 8, 8);
        assert_eq!((h.min, h.max), (0.0, 63.0));
        let img = h.image();
        assert_eq!(img.width(), 8);
        assert!(img.height() > 8);
        assert_eq!(img.get_pixel(0, 0).0, colour(0.0));
        assert_eq!(img.get_pixel(7, 7).0, colour(1.0));
        // The bar: the scale's ends at its ends.
        assert_eq!(img.get_pixel(0, 10).0, colour(0.0));
        assert_eq!(img.get_pixel(7, 10).0, colour(1.0));
        // "0" in white under the bar's left end.
        let text_y = 8 + 2 + 8 + 2;
        assert_eq!(img.get_pixel(1, text_y).0, [255, 255, 255, 255]);
    }
}

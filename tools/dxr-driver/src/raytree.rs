//! `--trace-image`: one pixel's ray tree (its TraceRays, as [`dxr_runtime::RaySegment`]s)
//! projected through the camera and drawn over the render.

use dxr_runtime::RaySegment;
use glam::{DVec2, DVec3, Vec3};

/// The pinhole camera of a render: the ray through normalized device coordinates `(x, y)` has
/// direction `x·u + y·v + w` (spec/run-files.md, "Camera convention").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraView {
    /// Where rays start.
    pub position: Vec3,
    /// Right, scaled by the half-width of the view at distance 1.
    pub u: Vec3,
    /// Up, scaled by the half-height.
    pub v: Vec3,
    /// Forward, unit length.
    pub w: Vec3,
}

impl CameraView {
    /// Where a world point appears in a `width × height` image (continuous pixel coordinates,
    /// pixel centres at `i + 0.5`), or `None` behind the camera (closer than `near` along w).
    pub fn project(&self, p: DVec3, width: u32, height: u32, near: f64) -> Option<DVec2> {
        let (u, v, w) = (self.u.as_dvec3(), self.v.as_dvec3(), self.w.as_dvec3());
        let d = p - self.position.as_dvec3();
        let depth = d.dot(w) / w.length_squared();
        if depth <= near {
            return None;
        }
        let x = d.dot(u) / u.length_squared() / depth;
        let y = d.dot(v) / v.length_squared() / depth;
        Some(DVec2::new(
            (x + 1.0) * 0.5 * width as f64,
            (1.0 - y) * 0.5 * height as f64,
        ))
    }
}

/// The colour of a segment: camera rays white, deeper rays yellow to red by depth, rays that
/// skip closest-hit shaders or end at their first hit (shadow and occlusion rays) cyan.
pub fn segment_colour(s: &RaySegment) -> [u8; 4] {
    const SKIP_CLOSEST_HIT: u32 = 0x08;
    const ACCEPT_FIRST_HIT: u32 = 0x04;
    if s.flags & (SKIP_CLOSEST_HIT | ACCEPT_FIRST_HIT) != 0 {
        return [0, 230, 255, 255];
    }
    match s.depth {
        0 | 1 => [255, 255, 255, 255],
        2 => [255, 220, 0, 255],
        3 => [255, 140, 0, 255],
        _ => [255, 40, 40, 255],
    }
}

/// Draws `tree` over `image` as seen by `camera`: each segment from `TMin` to its end (clipped
/// to the part in front of the camera), a magenta dot at each hit, and a green cross at
/// `pixel`, the traced one.
pub fn draw_ray_tree(
    image: &mut image::RgbaImage,
    camera: &CameraView,
    tree: &[RaySegment],
    pixel: (u32, u32),
) {
    let (w, h) = (image.width(), image.height());
    // Rays that miss run to TMax, which is often 1e30: far enough to reach the vanishing point.
    let far = 1e7;
    let near = 1e-4;
    let wv = camera.w.as_dvec3();
    for s in tree {
        let o = DVec3::from(s.origin.map(f64::from));
        let d = DVec3::from(s.direction.map(f64::from));
        let mut t0 = s.tmin as f64;
        let mut t1 = (s.tend as f64).min(far / d.length().max(1e-30));
        // The part in front of the camera: depth(t) = depth(o) + t·(d·w) > near.
        let depth_o = (o - camera.position.as_dvec3()).dot(wv) / wv.length_squared();
        let rate = d.dot(wv) / wv.length_squared();
        let limit = if rate != 0.0 {
            (near * 2.0 - depth_o) / rate
        } else {
            0.0
        };
        if rate > 0.0 {
            t0 = t0.max(limit);
        } else if rate < 0.0 {
            t1 = t1.min(limit);
        } else if depth_o <= near * 2.0 {
            continue;
        }
        // Also skips a NaN bound.
        if t0.partial_cmp(&t1).is_none_or(|o| o.is_gt()) {
            continue;
        }
        let (Some(a), Some(b)) = (
            camera.project(o + t0 * d, w, h, near),
            camera.project(o + t1 * d, w, h, near),
        ) else {
            continue;
        };
        line(image, a, b, segment_colour(s));
        if s.hit {
            if let Some(p) = camera.project(o + s.tend as f64 * d, w, h, near) {
                dot(image, p, [255, 0, 255, 255]);
            }
        }
    }
    let (px, py) = (pixel.0 as i64, pixel.1 as i64);
    for k in -3..=3i64 {
        put(image, px + k, py, [0, 255, 0, 255]);
        put(image, px, py + k, [0, 255, 0, 255]);
    }
}

fn put(image: &mut image::RgbaImage, x: i64, y: i64, c: [u8; 4]) {
    if x >= 0 && y >= 0 && (x as u32) < image.width() && (y as u32) < image.height() {
        image.put_pixel(x as u32, y as u32, c.into());
    }
}

fn dot(image: &mut image::RgbaImage, p: DVec2, c: [u8; 4]) {
    let (x, y) = (p.x.floor() as i64, p.y.floor() as i64);
    for dy in -1..=1 {
        for dx in -1..=1 {
            put(image, x + dx, y + dy, c);
        }
    }
}

/// A line from `a` to `b`, clipped to the image first (Liang–Barsky), one pixel per step.
fn line(image: &mut image::RgbaImage, a: DVec2, b: DVec2, c: [u8; 4]) {
    let (w, h) = (image.width() as f64, image.height() as f64);
    let d = b - a;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [(-d.x, a.x), (d.x, w - a.x), (-d.y, a.y), (d.y, h - a.y)] {
        if p == 0.0 {
            if q < 0.0 {
                return;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if t0 > t1 {
        return;
    }
    let (a, b) = (a + t0 * d, a + t1 * d);
    let steps = (b - a).abs().max_element().ceil().max(1.0) as i64;
    for i in 0..=steps {
        let p = a + (b - a) * (i as f64 / steps as f64);
        put(image, p.x.floor() as i64, p.y.floor() as i64, c);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera() -> CameraView {
        CameraView {
            position: Vec3::ZERO,
            u: Vec3::X,
            v: Vec3::Y,
            w: Vec3::Z,
        }
    }

    #[test]
    fn points_project_where_the_pixel_rays_go() {
        let c = camera();
        // The ray through the centre of pixel (0, 0) of a 2×2 image: ndc (−0.5, 0.5).
        let p = c
            .project(DVec3::new(-0.5, 0.5, 1.0) * 3.0, 2, 2, 1e-4)
            .unwrap();
        assert_eq!(p, DVec2::new(0.5, 0.5));
        assert!(c.project(DVec3::new(0.0, 0.0, -1.0), 2, 2, 1e-4).is_none());
    }

    #[test]
    fn a_segment_is_drawn_from_its_start_to_its_hit() {
        let mut img = image::RgbaImage::new(9, 9);
        let seg = RaySegment {
            depth: 2,
            origin: [-0.5, 0.0, 1.0],
            direction: [1.0, 0.0, 0.0],
            tmin: 0.0,
            tend: 1.0,
            hit: true,
            flags: 0,
        };
        draw_ray_tree(&mut img, &camera(), &[seg], (0, 0));
        // From x = 2.25 to 6.75 on the middle row, yellow, with the hit's dot at the end.
        assert_eq!(img.get_pixel(3, 4).0, [255, 220, 0, 255]);
        assert_eq!(img.get_pixel(6, 4).0, [255, 0, 255, 255]);
        assert_eq!(img.get_pixel(1, 4).0, [0, 0, 0, 0]);
        // The traced pixel's cross.
        assert_eq!(img.get_pixel(0, 2).0, [0, 255, 0, 255]);
    }
}

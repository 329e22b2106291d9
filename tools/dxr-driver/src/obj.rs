//! Wavefront OBJ, read in one pass over the text: what tobj's `load_obj_buf` gives with
//! `triangulate` and `single_index` (the reference the tests compare against), without its
//! per-line allocations and hashing, and with the line of every error. tobj is several times
//! slower (a `String` a line, a `Vec` a face, a hash lookup a face vertex) and names no line.
//!
//! Vertices are deduplicated as tobj does: within a model (a run of faces between `o`/`g`
//! lines and material changes), each distinct `(v, vt, vn)` triple is one output vertex, in
//! first-use order; the models are concatenated. Where tobj and this reader differ, on purpose:
//! a reference must point at an element defined above it (tobj accepts forward references
//! within a model); `l` and `p` elements are not surfaces and are skipped (tobj makes
//! degenerate triangles of them); vertex colours are ignored.

use crate::scene_data::Material;
use std::collections::HashMap;

/// A triangulated OBJ file.
#[derive(Debug, Default, PartialEq)]
pub(crate) struct Obj {
    pub positions: Vec<[f32; 3]>,
    /// Per vertex, where every face vertex names a normal.
    pub normals: Option<Vec<[f32; 3]>>,
    /// Per vertex, where every face vertex names a texture coordinate.
    pub uvs: Option<Vec<[f32; 2]>>,
    pub triangles: Vec<[u32; 3]>,
    /// Per triangle: 0 for no (or an unknown) material, else 1 + its index in `materials`.
    pub triangle_materials: Vec<u32>,
    /// The materials of the `mtllib` files, in file order.
    pub materials: Vec<Material>,
}

/// An MTL material as shaders read it.
fn from_mtl(m: &tobj::Material) -> Material {
    let kd = m.diffuse.unwrap_or([1.0; 3]);
    Material {
        base_color: [kd[0], kd[1], kd[2], m.dissolve.unwrap_or(1.0)],
        emissive: m.emissive.unwrap_or([0.0; 3]),
        roughness: m.shininess.map_or(1.0, |ns| (2.0 / (ns + 2.0)).sqrt()),
        ..Material::default()
    }
}

/// No `vt` or `vn` in a face vertex.
const NONE: u32 = u32::MAX;

/// The output vertex a position index was first used as in a model (the common case: one
/// `(vt, vn)` per position), so most face vertices need no hash lookup.
#[derive(Clone, Copy)]
struct Seen {
    model: u32,
    out: u32,
    vt: u32,
    vn: u32,
}

/// Parses `text`. `mtllib` loads a material library named by an `mtllib` line (its materials
/// and their indices by name), as tobj's material loader does.
pub(crate) fn parse<M: IntoIterator<Item = (String, usize)>>(
    text: &str,
    mut mtllib: impl FnMut(&str) -> (Vec<tobj::Material>, M),
) -> Result<Obj, String> {
    let mut out = Obj::default();
    let (mut pos, mut tex, mut nrm) = (Vec::<[f32; 3]>::new(), Vec::<[f32; 2]>::new(), Vec::new());
    let (mut normals, mut uvs) = (Vec::new(), Vec::new());
    let (mut all_normals, mut all_uvs) = (true, true);
    let mut seen: Vec<Seen> = Vec::new();
    let mut extra: HashMap<[u32; 3], u32> = HashMap::new();
    let (mut model, mut model_has_faces) = (0u32, false);
    let mut material: Option<usize> = None;
    let mut names: HashMap<String, usize> = HashMap::new();
    let mut face: Vec<u32> = Vec::new();
    for (i, line) in text.as_bytes().split(|&b| b == b'\n').enumerate() {
        let mut words = words(line);
        let Some(kind) = words.next() else { continue };
        let at = |why: &str| {
            let line = std::str::from_utf8(line).unwrap_or_default();
            format!("line {}: `{}`: {why}", i + 1, line.trim())
        };
        match kind {
            b"v" => {
                let mut v = [0.0f32; 7];
                let mut n = 0;
                for w in words {
                    if n == v.len() {
                        n += 1;
                        break;
                    }
                    v[n] = float(w).ok_or_else(|| at("a vertex needs 3 numbers"))?;
                    n += 1;
                }
                let p = match n {
                    0..=2 => return Err(at("a vertex needs 3 numbers")),
                    // x y z, or x y z and an RGB colour (ignored).
                    3 | 6 => [v[0], v[1], v[2]],
                    4 if v[3] == 0.0 => return Err(at("a vertex's w is 0")),
                    4 => [v[0] / v[3], v[1] / v[3], v[2] / v[3]],
                    _ => {
                        return Err(at(
                            "a vertex is 3 numbers, then a w or an RGB colour, or nothing",
                        ))
                    }
                };
                pos.push(p);
                seen.push(Seen {
                    model: u32::MAX,
                    out: 0,
                    vt: NONE,
                    vn: NONE,
                });
            }
            b"vt" => {
                tex.push(numbers(words).ok_or_else(|| at("a texture coordinate needs 2 numbers"))?)
            }
            b"vn" => nrm.push(numbers(words).ok_or_else(|| at("a normal needs 3 numbers"))?),
            b"f" => {
                face.clear();
                for r in words {
                    let mut k = [NONE; 3];
                    let r_text = || String::from_utf8_lossy(r);
                    let mut parts = r.split(|&b| b == b'/');
                    for (slot, (count, what)) in [
                        (pos.len(), "vertices"),
                        (tex.len(), "texture coordinates"),
                        (nrm.len(), "normals"),
                    ]
                    .into_iter()
                    .enumerate()
                    {
                        let Some(p) = parts.next() else { break };
                        if p.is_empty() && slot > 0 {
                            continue;
                        }
                        let ix = integer(p).ok_or_else(|| {
                            at(&format!("`{}` is not a vertex reference", r_text()))
                        })?;
                        let count = count as i64;
                        let resolved = if ix < 0 { count + ix + 1 } else { ix };
                        if ix == 0 || resolved < 1 || resolved > count {
                            return Err(at(&format!(
                                "`{}` refers past the {count} {what} defined above it",
                                r_text()
                            )));
                        }
                        k[slot] = (resolved - 1) as u32;
                    }
                    if parts.next().is_some() {
                        return Err(at(&format!("`{}` is not a vertex reference", r_text())));
                    }
                    // The output vertex of (v, vt, vn) in this model.
                    let s = &mut seen[k[0] as usize];
                    let index = if s.model == model && s.vt == k[1] && s.vn == k[2] {
                        s.out
                    } else {
                        let fresh = out.positions.len() as u32;
                        let index = if s.model != model {
                            *s = Seen {
                                model,
                                out: fresh,
                                vt: k[1],
                                vn: k[2],
                            };
                            fresh
                        } else {
                            *extra.entry(k).or_insert(fresh)
                        };
                        if index == fresh {
                            out.positions.push(pos[k[0] as usize]);
                            match k[1] {
                                NONE => all_uvs = false,
                                t => uvs.push(tex[t as usize]),
                            }
                            match k[2] {
                                NONE => all_normals = false,
                                n => normals.push(nrm[n as usize]),
                            }
                        }
                        index
                    };
                    face.push(index);
                }
                if face.len() < 3 {
                    return Err(at("a face needs at least 3 vertices"));
                }
                let m = material.map_or(0, |m| m as u32 + 1);
                for k in 1..face.len() - 1 {
                    out.triangles.push([face[0], face[k], face[k + 1]]);
                    out.triangle_materials.push(m);
                }
                model_has_faces = true;
            }
            // A new object or group ends the model (an empty one goes on).
            b"o" | b"g" if model_has_faces => {
                (model, model_has_faces) = (model + 1, false);
                extra.clear();
            }
            b"mtllib" => {
                // The name may hold spaces: the rest of the line after the first space.
                let name = rest(line);
                let (mats, map) = mtllib(name);
                let offset = out.materials.len();
                out.materials.extend(mats.iter().map(from_mtl));
                names.extend(map.into_iter().map(|(n, m)| (n, m + offset)));
            }
            b"usemtl" => {
                let name = rest(line);
                if name.is_empty() {
                    return Err(at("`usemtl` needs a material name"));
                }
                let next = names.get(name).copied();
                // A new material ends the model, as a new object does.
                if next != material && model_has_faces {
                    (model, model_has_faces) = (model + 1, false);
                    extra.clear();
                }
                material = next;
            }
            // Comments, smoothing groups, `l`/`p` elements, free-form geometry: not surfaces
            // this reader builds.
            _ => {}
        }
    }
    out.normals = all_normals.then_some(normals);
    out.uvs = all_uvs.then_some(uvs);
    Ok(out)
}

/// The words of a line, split at ASCII whitespace (`\r` included).
fn words(line: &[u8]) -> impl Iterator<Item = &[u8]> {
    line.split(u8::is_ascii_whitespace)
        .filter(|w| !w.is_empty())
}

/// The line after its first space, trimmed (tobj's reading of `mtllib` and `usemtl` names).
fn rest(line: &[u8]) -> &str {
    let line = std::str::from_utf8(line).unwrap_or_default();
    line.split_once(' ').unwrap_or_default().1.trim()
}

/// The first `N` words as numbers (more are allowed and ignored, as tobj ignores them).
fn numbers<'a, const N: usize>(mut words: impl Iterator<Item = &'a [u8]>) -> Option<[f32; N]> {
    let mut v = [0.0f32; N];
    for x in &mut v {
        *x = float(words.next()?)?;
    }
    Some(v)
}

/// A number as `f32::from_str` reads it. The plain decimals of mesh files with at most 7
/// significant digits and a small exponent (nearly all of them) take Clinger's fast path: the
/// digits and the power of ten are exact in f32, so one correctly rounded multiplication or
/// division gives the correctly rounded value. Everything else goes to the standard parser.
pub(crate) fn float(w: &[u8]) -> Option<f32> {
    const POW10: [f32; 11] = [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10];
    let (neg, digits) = split_sign(w);
    let (mut m, mut scale, mut n, mut dot) = (0u32, 0i32, 0usize, false);
    let mut plain = !digits.is_empty() && digits.len() <= 9;
    for &b in digits.iter().take(9) {
        match b {
            b'0'..=b'9' => {
                m = m * 10 + (b - b'0') as u32;
                n += 1;
                scale -= i32::from(dot);
            }
            b'.' if !dot => dot = true,
            _ => plain = false,
        }
    }
    if plain && n > 0 && m < 1 << 24 {
        let x = m as f32 / POW10[(-scale) as usize];
        return Some(if neg { -x } else { x });
    }
    std::str::from_utf8(w).ok()?.parse().ok()
}

/// A number's sign (`-` or `+`, which the standard parsers accept) and the rest.
fn split_sign(w: &[u8]) -> (bool, &[u8]) {
    match w.split_first() {
        Some((b'-', d)) => (true, d),
        Some((b'+', d)) => (false, d),
        _ => (false, w),
    }
}

/// A vertex reference's number as `i64::from_str` reads it (by hand up to 18 digits, which
/// cannot overflow).
pub(crate) fn integer(w: &[u8]) -> Option<i64> {
    let (neg, digits) = split_sign(w);
    if digits.is_empty() || digits.len() > 18 {
        return std::str::from_utf8(w).ok()?.parse().ok();
    }
    let mut x = 0i64;
    for &b in digits {
        if !b.is_ascii_digit() {
            return None;
        }
        x = x * 10 + (b - b'0') as i64;
    }
    Some(if neg { -x } else { x })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn no_mtl(_: &str) -> (Vec<tobj::Material>, Vec<(String, usize)>) {
        Default::default()
    }

    /// tobj's reading of `text` (triangulated, one index), in this reader's form.
    pub(crate) fn tobj_reading(text: &str, mtl: &str) -> Obj {
        let opts = tobj::LoadOptions {
            triangulate: true,
            single_index: true,
            ..Default::default()
        };
        let (models, materials) = tobj::load_obj_buf(&mut text.as_bytes(), &opts, |_| {
            tobj::load_mtl_buf(&mut mtl.as_bytes())
        })
        .expect("tobj reads it");
        let mut o = Obj {
            materials: materials.unwrap_or_default().iter().map(from_mtl).collect(),
            ..Obj::default()
        };
        let (mut normals, mut uvs) = (Vec::new(), Vec::new());
        let (mut all_normals, mut all_uvs) = (true, true);
        for m in models {
            let base = o.positions.len() as u32;
            let nv = m.mesh.positions.len() / 3;
            o.positions
                .extend(m.mesh.positions.chunks_exact(3).map(|p| [p[0], p[1], p[2]]));
            all_normals &= m.mesh.normals.len() == nv * 3;
            normals.extend(m.mesh.normals.chunks_exact(3).map(|n| [n[0], n[1], n[2]]));
            all_uvs &= m.mesh.texcoords.len() == nv * 2;
            uvs.extend(m.mesh.texcoords.chunks_exact(2).map(|t| [t[0], t[1]]));
            let mat = m.mesh.material_id.map_or(0, |i| i as u32 + 1);
            for t in m.mesh.indices.chunks_exact(3) {
                o.triangles.push([base + t[0], base + t[1], base + t[2]]);
                o.triangle_materials.push(mat);
            }
        }
        o.normals = all_normals.then_some(normals);
        o.uvs = all_uvs.then_some(uvs);
        o
    }

    fn ours(text: &str, mtl: &str) -> Obj {
        parse(text, |_| {
            tobj::load_mtl_buf(&mut mtl.as_bytes()).expect("the test's material library")
        })
        .expect("it reads")
    }

    const MTL: &str = "newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\nd 0.5\n";

    /// Files tobj reads as this reader does, compared whole: relative and mixed references,
    /// polygons, a vertex shared between objects (one output vertex per object), material
    /// changes within an object, an unknown material, w, colours, comments, CRLF and tabs.
    #[test]
    fn reads_what_tobj_reads() {
        let cases = [
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf -4 -3 -2\nf 2 4 3\n",
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv -1 0.5 0\nf 1 2 3 4 5\n",
            "# a quad\r\nv 0 0 0\r\nv 1 0 0\r\nv 1 1 0\r\nv 0 1 0\r\nf\t1 2\t3 4\r\n",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\n\
             f 1/1/1 2/2/1 3/3/1\nf 1/2/1 3/3/1 2/1/1\n",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 0 -1\nf 1//1 2//1 3//1\nf 1//2 3//2 2//2\n",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\n",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\no a\nf 1 2 3\ng b\nf 2 4 3\nf 1 2 4\no c\no d\nf 3 2 1\n",
            "mtllib lib.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nusemtl red\nf 1 2 3\n\
             usemtl blue\nf 2 4 3\nusemtl nosuch\nf 1 2 4\nusemtl blue\nusemtl blue\nf 1 3 4\n",
            "v 0 0 0 2\nv 2 0 0 2\nv 0 2 0 0.5\nf 1 2 3\n",
            "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf 1 2 3\n",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2 3\ns 1\nvp 0.5\n",
        ];
        for text in cases {
            assert_eq!(ours(text, MTL), tobj_reading(text, MTL), "{text}");
        }
        let o = ours(cases[8], MTL);
        assert_eq!(o.materials.len(), 2);
        assert_eq!(o.materials[1].base_color, [0.0, 0.0, 1.0, 0.5]);
        assert_eq!(o.triangle_materials, [1, 2, 0, 2]);
        assert_eq!(o.positions.len(), 12, "one vertex set per material run");
    }

    /// Errors name their line and what is wrong, including the cases tobj gets wrong (a
    /// forward or zero reference, a reference it multiplies into an overflow).
    #[test]
    fn errors_name_the_line() {
        let cases = [
            (
                "v 0 0 0\nv 1 0\n",
                "line 2: `v 1 0`: a vertex needs 3 numbers",
            ),
            ("v 0 0 zz\n", "line 1: `v 0 0 zz`: a vertex needs 3 numbers"),
            (
                "v 0 0 0 # note\n",
                "line 1: `v 0 0 0 # note`: a vertex needs 3 numbers",
            ),
            ("v 1 1 1 0\n", "line 1: `v 1 1 1 0`: a vertex's w is 0"),
            (
                "v 1 1 1 1 1\n",
                "a vertex is 3 numbers, then a w or an RGB colour",
            ),
            ("v 1 1 1 1 1 1 1 1\n", "a vertex is 3 numbers"),
            (
                "vt 0.5\n",
                "line 1: `vt 0.5`: a texture coordinate needs 2 numbers",
            ),
            ("vn 0 1 x\n", "line 1: `vn 0 1 x`: a normal needs 3 numbers"),
            (
                "v 0 0 0\nv 1 0 0\nf 1 2\n",
                "line 3: `f 1 2`: a face needs at least 3 vertices",
            ),
            (
                "v 0 0 0\nf 1 1 2\nv 1 0 0\n",
                "`2` refers past the 1 vertices defined above it",
            ),
            ("v 0 0 0\nf 0 1 1\n", "`0` refers past the 1 vertices"),
            ("v 0 0 0\nf -2 1 1\n", "`-2` refers past the 1 vertices"),
            (
                "v 0 0 0\nf 1/1 1 1\n",
                "`1/1` refers past the 0 texture coordinates",
            ),
            (
                "v 0 0 0\nvt 0 0\nf 1/-11 1 1\n",
                "`1/-11` refers past the 1 texture coordinates",
            ),
            ("v 0 0 0\nf 1//2 1 1\n", "`1//2` refers past the 0 normals"),
            ("v 0 0 0\nf 1/x 1 1\n", "`1/x` is not a vertex reference"),
            (
                "v 0 0 0\nvt 0 0\nvn 0 0 1\nf 1/1/1/1 1 1\n",
                "`1/1/1/1` is not a vertex reference",
            ),
            (
                "v 0 0 0\nf 99999999999999999999 1 1\n",
                "is not a vertex reference",
            ),
            (
                "usemtl\n",
                "line 1: `usemtl`: `usemtl` needs a material name",
            ),
        ];
        for (text, want) in cases {
            match parse(text, no_mtl) {
                Err(e) => assert!(e.contains(want), "{text:?}: {e}"),
                Ok(o) => panic!("{text:?} read: {o:?}"),
            }
        }
    }

    /// The fast path reads numbers bit for bit as the standard parser does, and hands it
    /// everything it does not take.
    #[test]
    fn numbers_read_as_the_standard_parser_reads_them() {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = move |n: u64| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state % n
        };
        let mut words: Vec<String> = [
            "0",
            "-0",
            "+0",
            "1.",
            ".5",
            "-.5",
            "00.00",
            "16777215",
            "16777216",
            "16777217",
            "0.16777217",
            "1677.7217",
            "123456789",
            "0.0000001",
            "9999999.9",
            "1e5",
            "-2.5E-3",
            "inf",
            "-nan",
            ".",
            "-",
            "+",
            "",
            "1.2.3",
            "1-2",
            "0x10",
            "1f",
            "١",
        ]
        .map(String::from)
        .to_vec();
        for _ in 0..200_000 {
            let len = 1 + next(11) as usize;
            let mut w: String = (0..len).map(|_| (b'0' + next(10) as u8) as char).collect();
            if next(4) != 0 {
                w.insert(next(len as u64 + 1) as usize, '.');
            }
            match next(3) {
                0 => w.insert(0, '-'),
                1 => w.insert(0, '+'),
                _ => {}
            }
            words.push(w);
        }
        for w in &words {
            let want = w.parse::<f32>().ok().map(f32::to_bits);
            assert_eq!(float(w.as_bytes()).map(f32::to_bits), want, "{w:?}");
        }
    }

    /// `l` and `p` elements are skipped, not made into degenerate triangles.
    #[test]
    fn lines_and_points_are_not_triangles() {
        let o = ours("v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\np 3\nf 1 2 3\n", "");
        assert_eq!(o.triangles, [[0, 1, 2]]);
    }

    /// The shared meshes read as tobj reads them (skipped where the files are absent).
    #[test]
    fn shared_meshes_read_as_tobj_reads_them() {
        let dir =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/meshes");
        for name in ["stanford-bunny.obj", "kitchen.obj"] {
            let path = dir.join(name);
            let Ok(text) = std::fs::read_to_string(&path) else {
                println!("skipped: {} not found", path.display());
                continue;
            };
            let o = ours(&text, "");
            assert!(o.triangles.len() > 50_000, "{name}");
            assert_eq!(o, tobj_reading(&text, ""), "{name}");
        }
    }
}

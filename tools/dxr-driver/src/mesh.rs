//! Mesh files: Wavefront OBJ (our reader, `obj.rs`; MTL libraries by tobj) and PLY (ours for plain
//! ASCII, else ply-rs-bw), optionally gzip-compressed.

use crate::scene_data::{Material, MeshAttributes, SceneData};
use dxr_scene::TriangleMesh;
use ply_rs_bw::{parser, ply};
use std::io::{BufRead, BufReader, Read};
use std::path::Path;

/// Loads a triangle mesh. Polygons are split into fans; every OBJ object and group goes into
/// the one mesh.
pub fn load(path: &Path) -> Result<TriangleMesh, String> {
    load_full(path).map(|(m, _)| m)
}

/// Loads a triangle mesh with its vertex attributes and materials: OBJ normals, texture
/// coordinates and `usemtl` materials from the `mtllib` file next to it (a missing .mtl file
/// leaves the default material); PLY positions only.
pub fn load_full(path: &Path) -> Result<(TriangleMesh, MeshAttributes), String> {
    let name = path.to_string_lossy().to_lowercase();
    let gz = name.ends_with(".gz");
    let base = name.trim_end_matches(".gz");
    let open = || std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()));
    let reader: Box<dyn BufRead> = if gz {
        Box::new(BufReader::new(flate2::read::GzDecoder::new(open()?)))
    } else {
        Box::new(BufReader::new(open()?))
    };
    if base.ends_with(".obj") {
        let dir = path.parent().unwrap_or(Path::new("")).to_path_buf();
        obj(reader, &dir).map_err(|e| format!("{}: {e}", path.display()))
    } else if base.ends_with(".ply") {
        ply_mesh(reader)
            .map(|m| (m, MeshAttributes::default()))
            .map_err(|e| format!("{}: {e}", path.display()))
    } else {
        Err(format!(
            "{}: unknown mesh format (expected .obj or .ply, optionally .gz)",
            path.display()
        ))
    }
}

/// `[+-]digits[.digits][(e|E)[+-]digits]`, a `.` with digits on both sides: ply-rs's number
/// grammar.
fn decimal(b: &[u8]) -> bool {
    let mut i = usize::from(matches!(b.first(), Some(b'-' | b'+')));
    let digits = |i: &mut usize| {
        let s = *i;
        while *i < b.len() && b[*i].is_ascii_digit() {
            *i += 1;
        }
        *i - s
    };
    let before = digits(&mut i);
    let mut after = 0;
    let dot = b.get(i) == Some(&b'.');
    if dot {
        i += 1;
        after = digits(&mut i);
    }
    if before == 0 || (dot && after == 0) {
        return false;
    }
    if matches!(b.get(i), Some(b'e' | b'E')) {
        i += 1;
        if matches!(b.get(i), Some(b'-' | b'+')) {
            i += 1;
        }
        if digits(&mut i) == 0 {
            return false;
        }
    }
    i == b.len()
}

fn obj(mut r: Box<dyn BufRead>, dir: &Path) -> Result<(TriangleMesh, MeshAttributes), String> {
    let mut text = String::new();
    r.read_to_string(&mut text).map_err(|e| e.to_string())?;
    // A missing or broken .mtl file is not an error: the default material stands in.
    let o = crate::obj::parse(&text, |p| tobj::load_mtl(dir.join(p)).unwrap_or_default())?;
    let mut materials = vec![Material::default()];
    materials.extend(o.materials);
    let mesh = TriangleMesh {
        positions: o.positions,
        indices: o.triangles,
    };
    let attrs = MeshAttributes {
        normals: o.normals,
        uvs: o.uvs,
        triangle_materials: o.triangle_materials,
        materials,
    };
    Ok((mesh, attrs))
}

struct Vertex([f32; 3]);
struct Face(Vec<u32>);

fn scalar(p: &ply::Property) -> Option<f64> {
    use ply::Property as P;
    Some(match p {
        P::Char(v) => *v as f64,
        P::UChar(v) => *v as f64,
        P::Short(v) => *v as f64,
        P::UShort(v) => *v as f64,
        P::Int(v) => *v as f64,
        P::UInt(v) => *v as f64,
        P::Float(v) => *v as f64,
        P::Double(v) => *v,
        _ => return None,
    })
}

impl ply::PropertyAccess for Vertex {
    fn new() -> Self {
        Vertex([0.0; 3])
    }
    fn set_property(&mut self, key: &str, property: ply::Property) -> ply::PropertyAccessResult {
        let i = match key {
            "x" => 0,
            "y" => 1,
            "z" => 2,
            _ => return ply::PropertyAccessResult::Set, // normals, colours: not needed
        };
        if let Some(v) = scalar(&property) {
            self.0[i] = v as f32;
        }
        ply::PropertyAccessResult::Set
    }
}

impl ply::PropertyAccess for Face {
    fn new() -> Self {
        Face(Vec::new())
    }
    fn set_property(&mut self, key: &str, property: ply::Property) -> ply::PropertyAccessResult {
        use ply::Property as P;
        if key == "vertex_indices" || key == "vertex_index" {
            self.0 = match property {
                P::ListInt(v) => v.into_iter().map(|i| i as u32).collect(),
                P::ListUInt(v) => v,
                P::ListUChar(v) => v.into_iter().map(|i| i as u32).collect(),
                P::ListShort(v) => v.into_iter().map(|i| i as u32).collect(),
                P::ListUShort(v) => v.into_iter().map(|i| i as u32).collect(),
                P::ListChar(v) => v.into_iter().map(|i| i as u32).collect(),
                _ => Vec::new(),
            };
        }
        ply::PropertyAccessResult::Set
    }
}

/// A reader that counts the bytes it hands out, for the byte offset of an error in a binary
/// PLY file (ply-rs counts lines, which a binary payload does not have).
struct Counting<R> {
    inner: R,
    pos: std::rc::Rc<std::cell::Cell<u64>>,
}

impl<R: BufRead> Read for Counting<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.pos.set(self.pos.get() + n as u64);
        Ok(n)
    }
}

impl<R: BufRead> BufRead for Counting<R> {
    fn fill_buf(&mut self) -> std::io::Result<&[u8]> {
        self.inner.fill_buf()
    }
    fn consume(&mut self, n: usize) {
        self.pos.set(self.pos.get() + n as u64);
        self.inner.consume(n)
    }
}

fn ply_mesh(mut r: impl Read) -> Result<TriangleMesh, String> {
    let mut bytes = Vec::new();
    r.read_to_end(&mut bytes).map_err(|e| e.to_string())?;
    // An ASCII file of plain vertices and faces is read by hand (ply-rs parsed the dragon's
    // 30 MB at 50 MB/s); anything else, or anything the fast reader does not take, goes to
    // ply-rs, which also words the errors.
    let pos = std::rc::Rc::new(std::cell::Cell::new(0u64));
    let mut header_reader = parser::Reader::new(Counting {
        inner: &bytes[..],
        pos: pos.clone(),
    });
    if let Ok(header) = parser::Parser::<Vertex>::new().read_header(&mut header_reader) {
        if header.encoding == ply::Encoding::Ascii {
            let body = &bytes[pos.get() as usize..];
            if let Some(mesh) = std::str::from_utf8(body)
                .ok()
                .and_then(|b| ply_ascii(&header, b))
            {
                return Ok(mesh);
            }
        }
    }
    ply_rs_mesh(&bytes)
}

/// A plain ASCII PLY body (elements `vertex` and `face`, scalar vertex properties, list face
/// properties of integers) read as ply-rs reads it: tokens of its number grammar separated by
/// spaces or tabs, consumed in property order (extra tokens on a line are ignored), each parsed
/// as its declared type. `None` for anything else.
fn ply_ascii(header: &ply::Header, body: &str) -> Option<TriangleMesh> {
    use ply::{PropertyType, ScalarType as S};
    let mut lines = body.as_bytes().split(|&b| b == b'\n');
    let mut mesh = TriangleMesh::default();
    // A decimal integer token as `str::parse` reads it for a type of `bits` bits (`signed` or
    // not: an unsigned type takes no `-`, not even on 0).
    fn int(t: &[u8], signed: bool, bits: u32) -> Option<i64> {
        if !signed && t.first() == Some(&b'-') {
            return None;
        }
        let x = crate::obj::integer(t)?;
        let (lo, hi) = if signed {
            (-(1i64 << (bits - 1)), (1i64 << (bits - 1)) - 1)
        } else {
            (0, (1i64 << bits) - 1)
        };
        (lo..=hi).contains(&x).then_some(x)
    }
    // An integer property's value (`None` for a float type).
    fn integer(t: &[u8], s: &S) -> Option<i64> {
        match s {
            S::Char => int(t, true, 8),
            S::UChar => int(t, false, 8),
            S::Short => int(t, true, 16),
            S::UShort => int(t, false, 16),
            S::Int => int(t, true, 32),
            S::UInt => int(t, false, 32),
            S::Float | S::Double => None,
        }
    }
    // A token's value as ply-rs and our property readers make it: a vertex value through f64
    // (a float in ply-rs's number grammar), a face index as `u32` bits (`None` for a float
    // list, which our face reader drops).
    fn scalar(t: &[u8], s: &S) -> Option<f64> {
        match s {
            S::Float => decimal(t)
                .then(|| crate::obj::float(t))
                .flatten()
                .map(f64::from),
            S::Double => decimal(t)
                .then(|| std::str::from_utf8(t).ok()?.parse::<f64>().ok())
                .flatten(),
            _ => integer(t, s).map(|x| x as f64),
        }
    }
    fn index(t: &[u8], s: &S) -> Option<u32> {
        integer(t, s).map(|x| x as u32)
    }
    /// What a property's tokens become.
    enum Op<'a> {
        /// A vertex scalar: coordinate `Some(axis)`, or read and dropped.
        Value(&'a S, Option<usize>),
        /// A list: its count, then its items (kept as the face's indices, or dropped).
        List(&'a S, bool),
    }
    let mut face = Vec::new();
    for (_, element) in &header.elements {
        let is_vertex = match element.name.as_str() {
            "vertex" => true,
            "face" => false,
            _ => return None,
        };
        let ops: Vec<Op> = element
            .properties
            .iter()
            .map(|(name, p)| match (&p.data_type, is_vertex) {
                (PropertyType::Scalar(s), true) => {
                    Some(Op::Value(s, ["x", "y", "z"].iter().position(|a| a == name)))
                }
                (PropertyType::Scalar(s), false) => Some(Op::Value(s, None)),
                (PropertyType::List(_, s), false) => Some(Op::List(
                    s,
                    name == "vertex_indices" || name == "vertex_index",
                )),
                _ => None,
            })
            .collect::<Option<_>>()?;
        for _ in 0..element.count {
            let line = lines.next()?;
            let line = line.strip_suffix(b"\r").unwrap_or(line);
            // Tokens separated by spaces and tabs, each checked by its reader: `decimal` for
            // floats, while `int` takes only `[+-]digits`, which `decimal` accepts.
            let mut at = 0;
            let mut next = || {
                while at < line.len() && matches!(line[at], b' ' | b'\t') {
                    at += 1;
                }
                let start = at;
                while at < line.len() && !matches!(line[at], b' ' | b'\t') {
                    at += 1;
                }
                (at > start).then(|| &line[start..at])
            };
            let mut v = [0.0f32; 3];
            face.clear();
            for op in &ops {
                match *op {
                    Op::Value(s, axis) => {
                        let x = scalar(next()?, s)?;
                        if let Some(a) = axis {
                            v[a] = x as f32;
                        }
                    }
                    Op::List(s, keep) => {
                        let n = int(next()?, false, 32)? as usize;
                        if keep {
                            face.clear();
                        }
                        for _ in 0..n {
                            let i = index(next()?, s)?;
                            if keep {
                                face.push(i);
                            }
                        }
                    }
                }
            }
            if is_vertex {
                mesh.positions.push(v);
            } else {
                for k in 1..face.len().saturating_sub(1) {
                    mesh.indices.push([face[0], face[k], face[k + 1]]);
                }
            }
        }
    }
    Some(mesh)
}

fn ply_rs_mesh(bytes: &[u8]) -> Result<TriangleMesh, String> {
    let pos = std::rc::Rc::new(std::cell::Cell::new(0u64));
    let mut r = parser::Reader::new(Counting {
        inner: BufReader::new(bytes),
        pos: pos.clone(),
    });
    let vp = parser::Parser::<Vertex>::new();
    let fp = parser::Parser::<Face>::new();
    let header = vp.read_header(&mut r).map_err(|e| e.to_string())?;
    let binary = header.encoding != ply::Encoding::Ascii;
    // In a binary payload the error's place is a byte offset, not a line.
    let located = |e: parser::ParseError| {
        let msg = e.to_string();
        if !binary {
            return msg;
        }
        let rest = match msg.split_once(": ") {
            Some((line, rest)) if line.starts_with("Line ") => rest.to_string(),
            _ => msg.clone(),
        };
        format!("byte {}: {}", pos.get(), rest.replace("\n\t", " "))
    };
    let mut mesh = TriangleMesh::default();
    for (_, element) in &header.elements {
        match element.name.as_str() {
            "vertex" => {
                let v = vp
                    .read_payload_for_element(&mut r, element, &header)
                    .map_err(located)?;
                mesh.positions = v.into_iter().map(|v| v.0).collect();
            }
            "face" => {
                let f = fp
                    .read_payload_for_element(&mut r, element, &header)
                    .map_err(located)?;
                for face in f {
                    for k in 1..face.0.len().saturating_sub(1) {
                        mesh.indices.push([face.0[0], face.0[k], face.0[k + 1]]);
                    }
                }
            }
            other => {
                return Err(format!(
                    "PLY element `{other}` is not supported (only vertex and face)"
                ))
            }
        }
    }
    Ok(mesh)
}

/// What the gltf crate assumes before it checks it: a GLB length of at least its header, and
/// accessor indices of primitive attributes in range (gltf-json 1.4's validation indexes the
/// accessors with a primitive's POSITION index and panics when it is out of range).
fn precheck_gltf(bytes: &[u8]) -> Result<(), String> {
    // A GLB header's length must cover the header itself (gltf 1.4 subtracts 12 from it).
    if bytes.starts_with(b"glTF") && bytes.len() >= 12 {
        let length = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]);
        if length < 12 {
            return Err(format!(
                "the GLB header gives a length of {length} bytes, less than the header's 12"
            ));
        }
    }
    let Ok(doc) = gltf::Gltf::from_slice_without_validation(bytes) else {
        return Ok(()); // `import` reports the syntax error
    };
    let accessors = doc.document.as_json().accessors.len();
    for (m, mesh) in doc.document.as_json().meshes.iter().enumerate() {
        for (p, prim) in mesh.primitives.iter().enumerate() {
            for (semantic, index) in &prim.attributes {
                if index.value() >= accessors {
                    return Err(format!(
                        "mesh {m} primitive {p}: the {} attribute names accessor {}, but the \
                         file has {accessors}",
                        semantic.to_string(),
                        index.value()
                    ));
                }
            }
        }
    }
    Ok(())
}

/// What the gltf crate's readers assume and would panic or loop on: accessor types (indices
/// unsigned scalars, positions and normals float vec3) and a node forest (each node at most one
/// parent, roots without one, so the walk ends).
fn validate_gltf(doc: &gltf::Document) -> Result<(), String> {
    use gltf::accessor::{DataType, Dimensions};
    for mesh in doc.meshes() {
        for prim in mesh.primitives() {
            let at = |what: &str, a: &gltf::Accessor| {
                format!(
                    "mesh {} primitive {}: the {what} accessor {} is {:?} {:?}",
                    mesh.index(),
                    prim.index(),
                    a.index(),
                    a.data_type(),
                    a.dimensions()
                )
            };
            // The readers compute `offset + stride × (count − 1) + size` and assume a stride
            // of at least the element's size.
            for (what, a) in prim
                .attributes()
                .map(|(sem, a)| (sem.to_string(), a))
                .chain(prim.indices().map(|a| ("index".to_string(), a)))
            {
                if a.count() == 0 {
                    return Err(format!("{}; it has no elements", at(&what, &a)));
                }
                if let Some(stride) = a.view().and_then(|v| v.stride()) {
                    if stride < a.size() {
                        return Err(format!(
                            "{}; its buffer view's byteStride {stride} is less than the element's {} bytes",
                            at(&what, &a),
                            a.size()
                        ));
                    }
                }
            }
            if let Some(a) = prim.indices() {
                if !matches!(a.data_type(), DataType::U8 | DataType::U16 | DataType::U32)
                    || a.dimensions() != Dimensions::Scalar
                {
                    return Err(format!(
                        "{}; indices must be unsigned byte, short or int scalars",
                        at("index", &a)
                    ));
                }
            }
            for (sem, name) in [
                (gltf::Semantic::Positions, "POSITION"),
                (gltf::Semantic::Normals, "NORMAL"),
            ] {
                if let Some(a) = prim.get(&sem) {
                    if a.data_type() != DataType::F32 || a.dimensions() != Dimensions::Vec3 {
                        return Err(format!("{}; {name} must be float VEC3", at(name, &a)));
                    }
                }
            }
        }
    }
    let mut parent: Vec<Option<usize>> = vec![None; doc.nodes().len()];
    for node in doc.nodes() {
        for child in node.children() {
            if child.index() == node.index() {
                return Err(format!("node {} is its own child", node.index()));
            }
            if let Some(p) = parent[child.index()] {
                return Err(format!(
                    "node {} has two parents ({p} and {}); glTF nodes form a tree",
                    child.index(),
                    node.index()
                ));
            }
            parent[child.index()] = Some(node.index());
        }
    }
    for scene in doc.scenes() {
        for root in scene.nodes() {
            if let Some(p) = parent[root.index()] {
                return Err(format!(
                    "scene {}: root node {} is also a child of node {p} (a cycle through the node tree)",
                    scene.index(),
                    root.index()
                ));
            }
        }
    }
    // With one parent each and parentless roots, every walk from a root ends; a cycle among
    // nodes no root reaches is never walked.
    Ok(())
}

/// A glTF 2.0 scene (.gltf or .glb) as a top-level structure: each mesh becomes a bottom-level
/// structure with one geometry per triangle primitive (in order), and each node that has a mesh
/// an instance with the node's world transform (InstanceID = the node index). The scene data
/// holds every primitive's normals, texture coordinates (set 0) and material, the document's
/// materials in order followed by a default one for primitives without.
pub fn load_gltf(
    path: &Path,
    options: &dxr_scene::BuildOptions,
) -> Result<(Vec<dxr_scene::Instance>, SceneData), String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    precheck_gltf(&bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    let (doc, buffers, _) = gltf::import(path).map_err(|e| format!("{}: {e}", path.display()))?;
    validate_gltf(&doc).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut blases: Vec<Option<std::sync::Arc<dxr_scene::Blas>>> = Vec::new();
    let mut data = SceneData::default();
    let mut materials: Vec<Material> = doc
        .materials()
        .map(|m| {
            let pbr = m.pbr_metallic_roughness();
            Material {
                base_color: pbr.base_color_factor(),
                emissive: m.emissive_factor(),
                metallic: pbr.metallic_factor(),
                roughness: pbr.roughness_factor(),
                alpha_cutoff: match m.alpha_mode() {
                    gltf::material::AlphaMode::Mask => m.alpha_cutoff().unwrap_or(0.5),
                    _ => -1.0,
                },
                double_sided: m.double_sided(),
            }
        })
        .collect();
    let default_material = materials.len() as u32;
    materials.push(Material::default());
    // Each mesh's first geometry record, for the instances.
    let mut first_record = Vec::new();
    for mesh in doc.meshes() {
        let mut geometries = Vec::new();
        first_record.push(data.geometries.len() as u32);
        for prim in mesh.primitives() {
            if prim.mode() != gltf::mesh::Mode::Triangles {
                continue;
            }
            let reader = prim.reader(|b| Some(&buffers[b.index()]));
            let Some(pos) = reader.read_positions() else {
                continue;
            };
            let positions: Vec<[f32; 3]> = pos.collect();
            let indices: Vec<u32> = match reader.read_indices() {
                Some(i) => i.into_u32().collect(),
                None => (0..positions.len() as u32).collect(),
            };
            let nv = positions.len();
            let normals: Option<Vec<[f32; 3]>> = reader.read_normals().map(|n| n.collect());
            let uvs: Option<Vec<[f32; 2]>> =
                reader.read_tex_coords(0).map(|t| t.into_f32().collect());
            let tri = TriangleMesh {
                positions,
                indices: indices
                    .chunks_exact(3)
                    .map(|t| [t[0], t[1], t[2]])
                    .collect(),
            };
            if tri.indices.iter().flatten().any(|i| *i as usize >= nv) {
                return Err(format!(
                    "{}: mesh {}: an index is out of range",
                    path.display(),
                    mesh.index()
                ));
            }
            let material = prim
                .material()
                .index()
                .map_or(default_material, |i| i as u32);
            let attrs = MeshAttributes {
                normals,
                uvs,
                ..Default::default()
            };
            let blas = dxr_scene::TriangleBlas::build_with(&tri, options)
                .map_err(|e| format!("{}: mesh {}: {e}", path.display(), mesh.index()))?;
            data.add_triangles_with(&tri, &attrs, material);
            geometries.push(dxr_scene::BlasGeometry {
                geometry: dxr_scene::Geometry::Triangles(blas),
                opaque: false,
                no_duplicate_anyhit: false,
                omm: None,
            });
        }
        blases.push(Some(std::sync::Arc::new(dxr_scene::Blas { geometries })));
    }
    data.materials = materials;
    let mut instances = Vec::new();
    let scene = doc.default_scene().or_else(|| doc.scenes().next());
    let Some(scene) = scene else {
        return Ok((instances, data));
    };
    let mut stack: Vec<(gltf::Node, glam::Mat4)> =
        scene.nodes().map(|n| (n, glam::Mat4::IDENTITY)).collect();
    // Depth-first in document order, so instance indices are stable.
    stack.reverse();
    while let Some((node, parent)) = stack.pop() {
        let world = parent * glam::Mat4::from_cols_array_2d(&node.transform().matrix());
        if let Some(mesh) = node.mesh() {
            let c = world.to_cols_array_2d();
            // glTF matrices are column-major; the instance transform is row-major 3×4.
            let transform = [
                [c[0][0], c[1][0], c[2][0], c[3][0]],
                [c[0][1], c[1][1], c[2][1], c[3][1]],
                [c[0][2], c[1][2], c[2][2], c[3][2]],
            ];
            instances.push(dxr_scene::Instance {
                transform,
                id: node.index() as u32 & 0xFF_FFFF,
                mask: 0xFF,
                contribution: 0,
                flags: 0,
                blas: blases.get(mesh.index()).cloned().flatten(),
            });
            data.instance_geometry
                .push(first_record.get(mesh.index()).copied().unwrap_or(u32::MAX));
        }
        let children: Vec<gltf::Node> = node.children().collect();
        for ch in children.into_iter().rev() {
            stack.push((ch, world));
        }
    }
    Ok((instances, data))
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEADER: &str = "ply\nformat ascii 1.0\ncomment test\n";

    /// The hand-written ASCII reader gives ply-rs's mesh, or leaves the file to it.
    fn agree(text: &str) -> Option<TriangleMesh> {
        let want = ply_rs_mesh(text.as_bytes());
        let got = ply_mesh(text.as_bytes());
        assert_eq!(got, want, "{text}");
        let pos = std::rc::Rc::new(std::cell::Cell::new(0u64));
        let mut r = parser::Reader::new(Counting {
            inner: text.as_bytes(),
            pos: pos.clone(),
        });
        let header = parser::Parser::<Vertex>::new().read_header(&mut r).ok()?;
        ply_ascii(&header, &text[pos.get() as usize..])
    }

    #[test]
    fn ascii_reader_matches_ply_rs() {
        let good = [
            // Extra vertex properties, a quad (a fan of two), a uchar/int list.
            "element vertex 4\nproperty float x\nproperty float nx\nproperty float y\nproperty float z\n\
             element face 1\nproperty list uchar int vertex_indices\nend_header\n\
             0 9 0 0\n1 9 0 0\n1 9 1 0\n+0 9 1e-3 -2.5E+2\n4 0 1 2 3\n",
            // CRLF, tabs, leading and trailing spaces, extra tokens, double and int vertices,
            // a face scalar before the list, `vertex_index`.
            "element vertex 3\r\nproperty double x\r\nproperty int y\r\nproperty uchar z\r\n\
             element face 2\r\nproperty uchar flags\r\nproperty list uint uint vertex_index\r\nend_header\r\n\
             \t0.1\t2  3 77\r\n 16777217 -4 255 \r\n0.3333333333 0 0\r\n7 3 0 1 2\r\n0 3 2 1 0\r\n",
            // Negative and char indices wrap as ply-rs's face reader makes them.
            "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n\
             element face 1\nproperty list uchar char vertex_indices\nend_header\n\
             1 2 3\n4 5 6\n7 8 9\n3 0 -1 2\n",
        ];
        for text in good {
            let text = format!("{HEADER}{text}");
            assert!(agree(&text).is_some(), "the fast reader takes:\n{text}");
        }
        let left_to_ply_rs = [
            // Too few tokens, a token outside the number grammar, a float list, an unknown
            // element, a missing line, a value out of its type's range.
            "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2\n",
            "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 .5\n",
            "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 nan\n",
            "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n\
             element face 1\nproperty list uchar float vertex_indices\nend_header\n1 2 3\n3 0 0 0\n",
            "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n\
             element edge 1\nproperty int a\nend_header\n1 2 3\n0\n",
            "element vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n",
            "element vertex 1\nproperty uchar x\nproperty float y\nproperty float z\nend_header\n256 2 3\n",
        ];
        for text in left_to_ply_rs {
            let text = format!("{HEADER}{text}");
            assert!(agree(&text).is_none(), "left to ply-rs:\n{text}");
        }
    }

    /// The shared dragon (ASCII PLY, gzip) reads the same through both readers.
    #[test]
    fn dragon_reads_the_same_through_both_readers() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../../shared/data/meshes/dragon_vrip.ply.gz");
        if !path.is_file() {
            println!("skipped: {} not found", path.display());
            return;
        }
        let mut bytes = Vec::new();
        flate2::read::GzDecoder::new(std::fs::File::open(&path).unwrap())
            .read_to_end(&mut bytes)
            .unwrap();
        let fast = ply_mesh(&bytes[..]).unwrap();
        assert_eq!(fast.indices.len(), 871_414);
        assert_eq!(fast, ply_rs_mesh(&bytes).unwrap());
    }
}

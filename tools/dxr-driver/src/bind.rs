//! Binding a run's resources: buffers (data, files, scene buffers), textures, samplers, constants.

use super::*;

pub(super) fn address_mode(s: &str, key: &str) -> Result<dxr_runtime::AddressMode, RunError> {
    use dxr_runtime::AddressMode as A;
    Ok(match s {
        "wrap" => A::Wrap,
        "clamp" => A::Clamp,
        "mirror" => A::Mirror,
        "border" => A::Border,
        other => {
            return Err(RunError::RunFile(format!(
            "{key} address = \"{other}\": expected \"wrap\", \"clamp\", \"mirror\" or \"border\""
        )))
        }
    })
}

/// Whether a run-file key names `b` by its explicit register: `t0`, `t0, space1` or
/// `register(u2, space1)` (space 0 when not written).
pub(super) fn names_register(key: &str, b: &dxr_abi::Binding) -> bool {
    let Some(r) = &b.register else {
        return false;
    };
    let k: String = key
        .chars()
        .filter(|c| !c.is_whitespace())
        .collect::<String>()
        .to_lowercase();
    let k = k
        .strip_prefix("register(")
        .and_then(|k| k.strip_suffix(')'))
        .unwrap_or(&k);
    let (reg, space) = match k.split_once(',') {
        Some((reg, sp)) => match sp.strip_prefix("space").and_then(|n| n.parse::<u32>().ok()) {
            Some(n) => (reg, n),
            None => return false,
        },
        None => (k, 0),
    };
    let mut chars = reg.chars();
    let class = chars.next();
    let index = chars.as_str().parse::<u32>().ok();
    class == Some(r.class) && index == Some(r.index) && space == r.space
}

/// The run-file entry for a binding: by its HLSL name, else by its register.
pub(super) fn lookup<'a, T>(
    map: &'a std::collections::BTreeMap<String, T>,
    b: &dxr_abi::Binding,
) -> Option<&'a T> {
    map.get(&b.name).or_else(|| {
        map.iter()
            .find(|(k, _)| names_register(k, b))
            .map(|(_, v)| v)
    })
}

pub(super) fn bind_resources(
    run: &Run,
    bindings: &mut Bindings,
    layout: &[dxr_abi::Binding],
    scene: &SceneData,
    rw_count: &dyn Fn(&str) -> u64,
    budget: &mut crate::budget::Budget,
) -> Result<(), RunError> {
    let spec = &run.spec;
    for name in spec
        .buffers
        .keys()
        .chain(spec.textures.keys())
        .chain(spec.samplers.keys())
    {
        if !layout
            .iter()
            .any(|b| &b.name == name || names_register(name, b))
        {
            let names: Vec<&str> = layout.iter().map(|b| b.name.as_str()).collect();
            return Err(RunError::RunFile(format!(
                "the run file binds `{name}`, which the shader does not declare (it declares: {}; a key may also be an explicit register such as \"t0, space1\")",
                names.join(", ")
            )));
        }
    }
    for b in layout {
        let key = |section: &str| format!("[{section}.{}]", b.name);
        let raw = (4, (vec![dxr_runtime::ElemScalar::Uint], vec![0]));
        let (buffer, writable) = match &b.kind {
            BindingKind::Buffer {
                stride,
                words,
                writable,
                shape,
                ..
            } => (
                Some((*stride, (words.clone(), shape.memory_order()))),
                *writable,
            ),
            BindingKind::ByteAddressBuffer { writable } => (Some(raw), *writable),
            _ => (None, false),
        };
        if let Some((stride, (kinds, order))) = buffer {
            let kinds = dxr_abi::WordKinds {
                words: kinds,
                order,
            };
            let spec_b = lookup(&spec.buffers, b);
            if let Some(s) = spec_b {
                let given = [
                    s.data.is_some(),
                    s.count.is_some(),
                    s.scene.is_some(),
                    s.file.is_some(),
                ];
                if given.iter().filter(|g| **g).count() > 1 {
                    return Err(RunError::RunFile(format!(
                        "{}: give one of `data`, `count`, `scene` and `file`",
                        key("buffers")
                    )));
                }
            }
            let data = match spec_b {
                Some(runfile::BufferSpec {
                    scene: Some(what), ..
                }) => scene_words(
                    what,
                    scene,
                    // Byte-address buffers take any layout.
                    if matches!(b.kind, BindingKind::ByteAddressBuffer { .. }) {
                        0
                    } else {
                        stride
                    },
                )
                .map_err(|e| RunError::RunFile(format!("{}: {e}", key("buffers"))))?,
                Some(runfile::BufferSpec {
                    file: Some(f),
                    data: None,
                    count: None,
                    ..
                }) => buffer_file(&run.base_dir.join(f), stride, &kinds)
                    .map_err(|e| RunError::RunFile(format!("{}: {e}", key("buffers"))))?,
                Some(s) => {
                    if let Some(n) = s.count {
                        budget.take(
                            &format!("{} (count = {n})", key("buffers")),
                            n as u64,
                            (stride as u64).div_ceil(4) * 4,
                        )?;
                    }
                    buffer_words(s, stride, &kinds)
                        .map_err(|e| RunError::RunFile(format!("{}: {e}", key("buffers"))))?
                }
                // Unfilled writable buffers: one element per thread (or `--buffer`'s count);
                // read-only ones: one zero element.
                None if writable => {
                    let words = rw_count(&b.name).saturating_mul((stride as u64).div_ceil(4));
                    budget.take(&format!("the writable buffer `{}`", b.name), words, 4)?;
                    if words > 1 << 28 {
                        return Err(RunError::RunFile(format!(
                            "{}: {words} words is too large a default; give a size with --buffer {}=COUNT or [buffers.{}] count",
                            key("buffers"), b.name, b.name
                        )));
                    }
                    vec![0; words as usize]
                }
                None => vec![0; (stride as usize).div_ceil(4)],
            };
            bindings
                .bind(&b.name, Resource::Buffer(data))
                .map_err(|e| RunError::RunFile(format!("{}: {e}", key("buffers"))))?;
            if let Some(c) = spec_b.and_then(|s| s.counter) {
                bindings
                    .set_counter(&b.name, c)
                    .map_err(|e| RunError::RunFile(format!("{}: {e}", key("buffers"))))?;
            }
            continue;
        }
        match &b.kind {
            BindingKind::Sampler => {
                let s = lookup(&spec.samplers, b).cloned().unwrap_or_default();
                let filter = match s.filter.as_deref().unwrap_or("linear") {
                    "linear" => dxr_runtime::Filter::Linear,
                    "point" => dxr_runtime::Filter::Point,
                    other => {
                        return Err(RunError::RunFile(format!(
                            "{} filter = \"{other}\": expected \"point\" or \"linear\"",
                            key("samplers")
                        )))
                    }
                };
                let both = s.address.as_deref().unwrap_or("wrap");
                let sampler = dxr_runtime::Sampler {
                    filter,
                    address_u: address_mode(
                        s.address_u.as_deref().unwrap_or(both),
                        &key("samplers"),
                    )?,
                    address_v: address_mode(
                        s.address_v.as_deref().unwrap_or(both),
                        &key("samplers"),
                    )?,
                    comparison: match s.comparison.as_deref() {
                        None => None,
                        Some(c) => Some(
                            dxr_abi::Comparison::ALL
                                .iter()
                                .find(|(n, _)| *n == c)
                                .map(|(_, f)| *f)
                                .ok_or_else(|| {
                                    let names: Vec<&str> =
                                        dxr_abi::Comparison::ALL.iter().map(|(n, _)| *n).collect();
                                    RunError::RunFile(format!(
                                        "{} comparison = \"{c}\": expected one of {}",
                                        key("samplers"),
                                        names.join(", ")
                                    ))
                                })?,
                        ),
                    },
                };
                bindings
                    .bind(&b.name, Resource::Sampler(sampler))
                    .map_err(RunError::Runtime)?;
            }
            BindingKind::Texture {
                texel,
                writable: true,
                ..
            } if lookup(&spec.textures, b).is_none() => {
                // A writable texture the run file does not size: one zero texel.
                bindings
                    .bind(&b.name, Resource::Texture2D(Texture::new(1, 1, *texel)))
                    .map_err(|e| RunError::RunFile(format!("{}: {e}", key("textures"))))?;
            }
            BindingKind::Texture2D { texel } | BindingKind::Texture { texel, .. } => {
                let Some(t) = lookup(&spec.textures, b) else {
                    continue;
                };
                let tex = load_texture(run, t, *texel)
                    .map_err(|e| RunError::RunFile(format!("{}: {e}", key("textures"))))?;
                bindings
                    .bind(&b.name, Resource::Texture2D(tex))
                    .map_err(|e| RunError::RunFile(format!("{}: {e}", key("textures"))))?;
            }
            _ => {}
        }
    }
    Ok(())
}

/// A scene mesh's positions (float3 words) or indices (uint3 words).
pub(super) fn scene_words(what: &str, scene: &SceneData, stride: u32) -> Result<Vec<u32>, String> {
    let (words, per) = scene.words(what)?;
    if stride != 0 && stride != per * 4 {
        return Err(format!(
            "scene = \"{what}\" has {}-byte elements, but the shader's have {stride} bytes",
            per * 4
        ));
    }
    Ok(words)
}

/// A buffer's contents from a file: JSON numbers (nested arrays flattened) or raw words.
pub(super) fn buffer_file(
    path: &Path,
    stride: u32,
    kinds: &dxr_abi::WordKinds,
) -> Result<Vec<u32>, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("file = \"{}\": {e}", path.display()))?;
    let words: Vec<u32> = if path.extension().is_some_and(|e| e == "json") {
        let v: serde_json::Value = serde_json::from_slice(&bytes)
            .map_err(|e| format!("file = \"{}\": {e}", path.display()))?;
        let mut flat = Vec::new();
        fn walk(v: &serde_json::Value, out: &mut Vec<serde_json::Number>) -> Result<(), String> {
            match v {
                serde_json::Value::Number(n) => out.push(n.clone()),
                serde_json::Value::Array(a) => {
                    for x in a {
                        walk(x, out)?;
                    }
                }
                serde_json::Value::Bool(b) => out.push((*b as u32).into()),
                other => {
                    return Err(format!(
                        "expected numbers or arrays of numbers, found {other}"
                    ))
                }
            }
            Ok(())
        }
        walk(&v, &mut flat)?;
        let nums: Vec<(f64, Option<i128>)> = flat
            .iter()
            .map(|n| {
                let int = n
                    .as_i64()
                    .map(|i| i as i128)
                    .or_else(|| n.as_u64().map(|u| u as i128));
                (n.as_f64().unwrap_or(0.0), int)
            })
            .collect();
        kinds.encode(&nums)?
    } else {
        if !bytes.len().is_multiple_of(4) {
            return Err(format!(
                "file = \"{}\": {} bytes is not a whole number of 32-bit words",
                path.display(),
                bytes.len()
            ));
        }
        bytes
            .chunks_exact(4)
            .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect()
    };
    let per = (stride as usize).div_ceil(4).max(1);
    if !words.len().is_multiple_of(per) {
        return Err(format!(
            "file = \"{}\" holds {} words, not a whole number of {stride}-byte elements",
            path.display(),
            words.len()
        ));
    }
    Ok(words)
}

pub(super) fn buffer_words(
    s: &runfile::BufferSpec,
    stride: u32,
    kinds: &dxr_abi::WordKinds,
) -> Result<Vec<u32>, String> {
    match (&s.data, s.count) {
        (Some(values), None) => {
            let mut nums = Vec::with_capacity(values.len());
            for v in values {
                nums.extend(runfile::value_numbers(v)?);
            }
            let out = kinds.encode(&nums)?;
            if (out.len() * 4) % stride.max(1) as usize != 0 {
                return Err(format!(
                    "{} values do not make whole {stride}-byte elements",
                    nums.len()
                ));
            }
            Ok(out)
        }
        (None, Some(n)) => Ok(vec![0; n as usize * (stride as usize).div_ceil(4)]),
        _ => Err("give either `data` or `count`".into()),
    }
}

pub(super) fn srgb_decode(c: u8) -> f32 {
    let s = c as f32 / 255.0;
    if s <= 0.04045 {
        s / 12.92
    } else {
        ((s + 0.055) / 1.055).powf(2.4)
    }
}

pub(super) fn load_texture(
    run: &Run,
    t: &runfile::TextureSpec,
    texel: dxr_runtime::ElemType,
) -> Result<Texture, String> {
    let n = texel.components as usize;
    let files: Vec<&String> = match (&t.file, &t.files) {
        (Some(f), None) => vec![f],
        (None, Some(fs)) => fs.iter().collect(),
        (Some(_), Some(_)) => return Err("give `file` or `files`, not both".into()),
        (None, None) => Vec::new(),
    };
    if !files.is_empty() {
        let mut tex: Option<Texture> = None;
        for (layer, file) in files.iter().enumerate() {
            let path = run.base_dir.join(file);
            let img = image::open(&path)
                .map_err(|e| format!("{}: {e}", path.display()))?
                .to_rgba8();
            let t = tex.get_or_insert_with(|| {
                Texture::with_layers(img.width(), img.height(), files.len() as u32, texel)
            });
            if (img.width(), img.height()) != (t.width, t.height) {
                return Err(format!(
                    "{}: {}×{}, but the first layer is {}×{}",
                    path.display(),
                    img.width(),
                    img.height(),
                    t.width,
                    t.height
                ));
            }
            let base = layer * (t.width * t.height) as usize;
            for (i, p) in img.pixels().enumerate() {
                for c in 0..n {
                    // Colour is sRGB-encoded in the file; alpha is linear.
                    let v = if c < 3 {
                        srgb_decode(p.0[c])
                    } else {
                        p.0[3] as f32 / 255.0
                    };
                    t.data[(base + i) * n + c] = v.to_bits();
                }
            }
        }
        return tex.ok_or_else(|| "`files` is empty".to_string());
    }
    let (Some(w), Some(h)) = (t.width, t.height) else {
        return Err("give either `file`, `files` or `width`, `height` and `data`".into());
    };
    let layers = t.layers.unwrap_or(1).max(1);
    // Without `data`: zero texels (for textures the shaders write).
    let zeros;
    let data = match &t.data {
        Some(d) => d,
        None => {
            zeros = vec![0.0; (w * h * layers) as usize * n];
            &zeros
        }
    };
    if data.len() != (w * h * layers) as usize * n {
        return Err(format!(
            "{w}×{h}×{layers} texels of {n} components need {} values, got {}",
            w * h * layers * n as u32,
            data.len()
        ));
    }
    let mut tex = Texture::with_layers(w, h, layers, texel);
    for (d, v) in tex.data.iter_mut().zip(data) {
        // Values are numbers; integer texels store them as integers.
        *d = match texel.scalar {
            dxr_runtime::ElemScalar::Float => v.to_bits(),
            dxr_runtime::ElemScalar::Int => *v as i32 as u32,
            _ => *v as u32,
        };
    }
    Ok(tex)
}

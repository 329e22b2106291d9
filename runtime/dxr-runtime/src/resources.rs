//! Resources and their binding to the slots a library declares.

use crate::{AccelerationStructure, Pipeline, RuntimeError};
use dxr_abi::{Binding, BindingKind, ElemScalar, ElemType, ResourceDesc, ResourceKind};
use std::sync::Arc;

/// A texture of 32-bit components: `layers` 2D images (array slices, 3D slices or cube
/// faces; 1 for a 2D texture), rows tightly packed, layer after layer.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Layers.
    pub layers: u32,
    /// The texel type.
    pub texel: ElemType,
    /// `width × height × layers × components` words (f32, i32 or u32 bits).
    pub data: Vec<u32>,
}

impl Texture {
    /// A zero-filled 2D texture.
    pub fn new(width: u32, height: u32, texel: ElemType) -> Texture {
        Texture::with_layers(width, height, 1, texel)
    }

    /// A zero-filled texture of `layers` images.
    pub fn with_layers(width: u32, height: u32, layers: u32, texel: ElemType) -> Texture {
        Texture {
            width,
            height,
            layers,
            texel,
            data: vec![
                0;
                width as usize
                    * height as usize
                    * layers as usize
                    * texel.components as usize
            ],
        }
    }

    /// The components of texel `(x, y)` as floats (integer texels are converted).
    pub fn texel_f32(&self, x: u32, y: u32) -> Vec<f32> {
        let n = self.texel.components as usize;
        let i = (y as usize * self.width as usize + x as usize) * n;
        self.data[i..i + n]
            .iter()
            .map(|&w| self.word_f32(w))
            .collect()
    }

    /// One component word of this texture's texel type as a float, as [`Texture::texel_f32`]
    /// converts it (for readers that walk `data` themselves).
    pub fn word_f32(&self, w: u32) -> f32 {
        match self.texel.scalar {
            ElemScalar::Float => f32::from_bits(w),
            ElemScalar::Int => w as i32 as f32,
            // Textures hold 32-bit texels only (sema rejects 64-bit texel types).
            _ => w as f32,
        }
    }
}

/// How a sampler filters.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Filter {
    /// The nearest texel.
    Point = 0,
    /// Bilinear.
    Linear = 1,
}

/// What a sampler does outside [0, 1].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AddressMode {
    /// Repeat.
    Wrap = 0,
    /// Clamp to the edge texel.
    Clamp = 1,
    /// Repeat mirrored.
    Mirror = 2,
    /// Transparent black outside.
    Border = 3,
}

/// A `SamplerState`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Sampler {
    /// Filtering.
    pub filter: Filter,
    /// Addressing of u.
    pub address_u: AddressMode,
    /// Addressing of v.
    pub address_v: AddressMode,
    /// A `SamplerComparisonState`'s function (`SampleCmp*`, `GatherCmp*`).
    pub comparison: Option<dxr_abi::Comparison>,
}

impl Default for Sampler {
    /// Linear filtering with wrapping, the most common sampler in ray-tracing samples.
    fn default() -> Self {
        Sampler {
            filter: Filter::Linear,
            address_u: AddressMode::Wrap,
            address_v: AddressMode::Wrap,
            comparison: None,
        }
    }
}

/// A resource bound to a slot.
#[derive(Clone, Debug)]
pub enum Resource {
    /// Constant-buffer bytes in the packed layout.
    ConstantBuffer(Vec<u8>),
    /// An acceleration structure.
    AccelerationStructure(Arc<AccelerationStructure>),
    /// A 2D texture (for `RWTexture2D` and `Texture2D` bindings).
    Texture2D(Texture),
    /// Buffer contents as 32-bit words (structured, typed and byte-address buffers).
    Buffer(Vec<u32>),
    /// A sampler.
    Sampler(Sampler),
}

/// The resources for one pipeline's bindings, by slot.
#[derive(Debug)]
pub struct Bindings {
    layout: Vec<Binding>,
    slots: Vec<Option<Resource>>,
    /// The hidden counter of each slot's structured buffer (`IncrementCounter`, `Append`,
    /// `Consume`): set before a dispatch, updated by it.
    pub(crate) counters: Vec<u32>,
}

impl Bindings {
    /// Empty bindings for a pipeline; constant buffers start zero-filled.
    pub fn new(pipeline: &Pipeline) -> Bindings {
        Bindings::for_layout(&pipeline.reflection.bindings)
    }

    /// Empty bindings for a binding layout.
    pub fn for_layout(layout: &[Binding]) -> Bindings {
        let n = layout
            .iter()
            .map(|b| b.slot as usize + 1)
            .max()
            .unwrap_or(0);
        let mut slots = vec![None; n];
        for b in layout {
            if let BindingKind::ConstantBuffer { size, .. } = &b.kind {
                slots[b.slot as usize] = Some(Resource::ConstantBuffer(vec![0; *size as usize]));
            }
        }
        Bindings {
            layout: layout.to_vec(),
            counters: vec![0; slots.len()],
            slots,
        }
    }

    /// Sets the hidden counter of the structured buffer `name` (a ConsumeStructuredBuffer's
    /// count of elements to consume, say).
    pub fn set_counter(&mut self, name: &str, value: u32) -> Result<(), RuntimeError> {
        let slot = self.binding(name)?.slot as usize;
        self.counters[slot] = value;
        Ok(())
    }

    /// The hidden counter of the structured buffer `name` (after a dispatch: how many elements
    /// an AppendStructuredBuffer received).
    pub fn counter(&self, name: &str) -> Option<u32> {
        let b = self.layout.iter().find(|b| b.name == name)?;
        self.counters.get(b.slot as usize).copied()
    }

    fn binding(&self, name: &str) -> Result<&Binding, RuntimeError> {
        self.layout.iter().find(|b| b.name == name).ok_or_else(|| {
            let names: Vec<&str> = self.layout.iter().map(|b| b.name.as_str()).collect();
            RuntimeError::Binding(format!(
                "the shader declares no resource `{name}` (it declares: {})",
                names.join(", ")
            ))
        })
    }

    /// Binds a resource by the name the shader declares, checking its kind. A name several
    /// bindings share (an entry of `ResourceDescriptorHeap` the shader reads as several
    /// resource types) binds the first of them, in declaration order, whose kind fits and
    /// that is not bound yet (else the first that fits): bind once per type it is read as.
    pub fn bind(&mut self, name: &str, r: Resource) -> Result<(), RuntimeError> {
        let b = self.binding(name)?.clone();
        let shared: Vec<Binding> = self
            .layout
            .iter()
            .filter(|x| x.name == name)
            .cloned()
            .collect();
        if shared.len() > 1 {
            let fits: Vec<&Binding> = shared
                .iter()
                .filter(|x| Self::check(x, name, &r).is_ok())
                .collect();
            let Some(target) = fits
                .iter()
                .find(|x| self.slots[x.slot as usize].is_none())
                .or(fits.first())
            else {
                return Self::check(&b, name, &r);
            };
            self.slots[target.slot as usize] = Some(r);
            return Ok(());
        }
        Self::check(&b, name, &r)?;
        self.slots[b.slot as usize] = Some(r);
        Ok(())
    }

    /// Whether `r` fits binding `b` (named `name` in messages).
    fn check(b: &Binding, name: &str, r: &Resource) -> Result<(), RuntimeError> {
        match (&b.kind, r) {
            (BindingKind::ConstantBuffer { size, .. }, Resource::ConstantBuffer(bytes)) => {
                if bytes.len() < *size as usize {
                    return Err(RuntimeError::Binding(format!(
                        "constant buffer `{name}` needs {size} bytes, got {}",
                        bytes.len()
                    )));
                }
            }
            (BindingKind::AccelerationStructure, Resource::AccelerationStructure(_)) => {}
            (BindingKind::Sampler, Resource::Sampler(_)) => {}
            (BindingKind::ByteAddressBuffer { .. }, Resource::Buffer(_)) => {}
            (BindingKind::Buffer { stride, hlsl, .. }, Resource::Buffer(words)) => {
                if *stride == 0 || (words.len() * 4) % *stride as usize != 0 {
                    return Err(RuntimeError::Binding(format!(
                        "`{name}` is {hlsl} with {stride}-byte elements, but the data has {} bytes",
                        words.len() * 4
                    )));
                }
            }
            (BindingKind::Texture2D { texel }, Resource::Texture2D(t)) => {
                if t.texel != *texel {
                    return Err(RuntimeError::Binding(format!(
                        "`{name}` is Texture2D<{}>, but the bound texture holds {}",
                        texel.hlsl(),
                        t.texel.hlsl()
                    )));
                }
            }
            (BindingKind::Texture { shape, texel, .. }, Resource::Texture2D(t)) => {
                let why = match shape {
                    dxr_abi::TextureShape::Tex1D if t.height != 1 || t.layers != 1 => {
                        Some("one row and one layer")
                    }
                    dxr_abi::TextureShape::Cube if t.layers != 6 || t.width != t.height => {
                        Some("six square faces")
                    }
                    dxr_abi::TextureShape::Tex1DArray if t.height != 1 => Some("one row"),
                    dxr_abi::TextureShape::CubeArray
                        if t.layers == 0 || t.layers % 6 != 0 || t.width != t.height =>
                    {
                        Some("six square faces per cube")
                    }
                    _ => None,
                };
                if let Some(why) = why {
                    return Err(RuntimeError::Binding(format!(
                        "`{name}` is a {}, which needs {why}; the bound texture is {}×{} with {} layers",
                        shape.hlsl(),
                        t.width,
                        t.height,
                        t.layers
                    )));
                }
                if t.texel != *texel {
                    return Err(RuntimeError::Binding(format!(
                        "`{name}` is {}<{}>, but the bound texture holds {}",
                        shape.hlsl(),
                        texel.hlsl(),
                        t.texel.hlsl()
                    )));
                }
            }
            (BindingKind::RwTexture2D { texel }, Resource::Texture2D(t)) => {
                if t.texel != *texel {
                    return Err(RuntimeError::Binding(format!(
                        "`{name}` is RWTexture2D<{}>, but the bound texture holds {}",
                        texel.hlsl(),
                        t.texel.hlsl()
                    )));
                }
            }
            (kind, _) => {
                return Err(RuntimeError::Binding(format!(
                    "`{name}` is declared as {}, which does not match the bound resource",
                    kind_name(kind)
                )))
            }
        }
        Ok(())
    }

    /// Writes one constant-buffer field (a global such as `wsCamPos`) from 32-bit words.
    pub fn set_field(&mut self, field: &str, words: &[u32]) -> Result<(), RuntimeError> {
        for b in &self.layout {
            let BindingKind::ConstantBuffer { fields, .. } = &b.kind else {
                continue;
            };
            let Some(f) = fields.iter().find(|f| f.name == field) else {
                continue;
            };
            if words.len() != f.words() {
                return Err(RuntimeError::Binding(format!(
                    "`{field}` is {}, which needs {} values, got {}",
                    f.hlsl(),
                    f.words(),
                    words.len()
                )));
            }
            let Some(Resource::ConstantBuffer(bytes)) = &mut self.slots[b.slot as usize] else {
                return Err(RuntimeError::Binding(format!(
                    "constant buffer `{}` is not bound",
                    b.name
                )));
            };
            for (w, o) in words.iter().zip(f.word_offsets()) {
                let o = o as usize;
                bytes[o..o + 4].copy_from_slice(&w.to_le_bytes());
            }
            return Ok(());
        }
        Err(RuntimeError::Binding(format!(
            "no constant-buffer field named `{field}`"
        )))
    }

    /// Writes a float or float-vector constant-buffer field.
    pub fn set_field_f32(&mut self, field: &str, values: &[f32]) -> Result<(), RuntimeError> {
        let words: Vec<u32> = values.iter().map(|v| v.to_bits()).collect();
        self.set_field(field, &words)
    }

    /// The resource bound under `name`.
    pub fn get(&self, name: &str) -> Option<&Resource> {
        let b = self.layout.iter().find(|b| b.name == name)?;
        self.slots.get(b.slot as usize)?.as_ref()
    }

    /// The buffer words bound under `name`.
    pub fn buffer(&self, name: &str) -> Option<&[u32]> {
        match self.get(name) {
            Some(Resource::Buffer(w)) => Some(w),
            _ => None,
        }
    }

    /// The texture bound under `name`.
    pub fn texture(&self, name: &str) -> Option<&Texture> {
        match self.get(name) {
            Some(Resource::Texture2D(t)) => Some(t),
            _ => None,
        }
    }

    /// Takes the texture bound under `name` out of the bindings.
    pub fn take_texture(&mut self, name: &str) -> Option<Texture> {
        let b = self.layout.iter().find(|b| b.name == name)?;
        match self.slots.get_mut(b.slot as usize)?.take() {
            Some(Resource::Texture2D(t)) => Some(t),
            other => {
                self.slots[b.slot as usize] = other;
                None
            }
        }
    }

    /// The binding layout.
    pub fn layout(&self) -> &[Binding] {
        &self.layout
    }

    /// Builds the descriptor array generated code reads (unbound slots are null descriptors).
    /// The descriptors point into `self`, which must stay borrowed while they are used.
    /// The descriptor array: a null descriptor, then one per slot (generated code addresses
    /// slot `s` at `resources + s` and may use `resources[-1]` as a null descriptor, for
    /// resource-array indices out of range).
    pub(crate) fn descriptors(&mut self) -> Result<Vec<ResourceDesc>, RuntimeError> {
        let mut out = Vec::with_capacity(self.slots.len() + 1);
        out.push(ResourceDesc {
            data: zero_page(),
            ..ResourceDesc::NULL
        });
        for (i, s) in self.slots.iter_mut().enumerate() {
            let binding_kind = self
                .layout
                .iter()
                .find(|b| b.slot as usize == i)
                .map(|b| b.kind.clone());
            let empty = ResourceDesc::NULL;
            let d = match s {
                // An unbound slot acts as a null descriptor: reads give 0, writes are dropped,
                // and a null acceleration structure makes every ray miss.
                None => empty,
                Some(Resource::ConstantBuffer(bytes)) => ResourceDesc {
                    data: bytes.as_mut_ptr(),
                    len: bytes.len() as u64,
                    kind: ResourceKind::ConstantBuffer as u32,
                    ..empty
                },
                Some(Resource::AccelerationStructure(a)) => ResourceDesc {
                    data: Arc::as_ptr(a) as *mut u8,
                    kind: ResourceKind::AccelerationStructure as u32,
                    ..empty
                },
                Some(Resource::Buffer(words)) => {
                    let stride = match &binding_kind {
                        Some(BindingKind::Buffer { stride, .. }) => *stride,
                        _ => 4,
                    };
                    let len = 4 * words.len() as u64;
                    ResourceDesc {
                        data: words.as_mut_ptr() as *mut u8,
                        len,
                        width: (len / stride.max(1) as u64) as u32,
                        height: 1,
                        depth: 1,
                        stride,
                        kind: ResourceKind::Buffer as u32,
                        _pad: 0,
                    }
                }
                Some(Resource::Sampler(s)) => ResourceDesc {
                    width: s.filter as u32,
                    height: s.address_u as u32,
                    depth: s.address_v as u32,
                    stride: s.comparison.map_or(0, |c| c as u32),
                    kind: ResourceKind::Sampler as u32,
                    ..empty
                },
                Some(Resource::Texture2D(t)) => ResourceDesc {
                    data: t.data.as_mut_ptr() as *mut u8,
                    len: 4 * t.data.len() as u64,
                    width: t.width,
                    height: t.height,
                    depth: t.layers,
                    stride: t.texel.size(),
                    kind: ResourceKind::RwTexture2D as u32,
                    _pad: 0,
                },
            };
            let mut d = d;
            if d.len == 0 && d.kind != ResourceKind::AccelerationStructure as u32 {
                d.data = zero_page();
            }
            out.push(d);
        }
        Ok(out)
    }

    /// Every bound acceleration structure.
    pub(crate) fn accels(&self) -> impl Iterator<Item = &Arc<AccelerationStructure>> {
        self.slots.iter().filter_map(|s| match s {
            Some(Resource::AccelerationStructure(a)) => Some(a),
            _ => None,
        })
    }

    /// The acceleration structure at `slot`.
    pub(crate) fn accel(&self, slot: u32) -> Option<&Arc<AccelerationStructure>> {
        match self.slots.get(slot as usize)? {
            Some(Resource::AccelerationStructure(a)) => Some(a),
            _ => None,
        }
    }
}

/// Zeros that generated code may read through a descriptor with no data: its loads are
/// branchless (load, then select 0 when out of range) at `data + offset`, where the offset stays
/// below a constant buffer's 64 KiB or a structured element's size, plus one vector. Never
/// written: stores are branch-guarded by the same range check.
#[repr(C, align(64))]
struct ZeroPage([u8; 65536 + 256]);
static ZERO_PAGE: ZeroPage = ZeroPage([0; 65536 + 256]);

fn zero_page() -> *mut u8 {
    ZERO_PAGE.0.as_ptr() as *mut u8
}

fn kind_name(k: &BindingKind) -> &'static str {
    match k {
        BindingKind::ConstantBuffer { .. } => "constant buffer",
        BindingKind::AccelerationStructure => "RaytracingAccelerationStructure",
        BindingKind::RwTexture2D { .. } => "RWTexture2D",
        BindingKind::Texture2D { .. } => "Texture2D",
        BindingKind::Texture { shape, .. } => shape.hlsl(),
        BindingKind::Sampler => "SamplerState",
        BindingKind::Buffer { .. } => "buffer",
        BindingKind::ByteAddressBuffer { .. } => "ByteAddressBuffer",
    }
}

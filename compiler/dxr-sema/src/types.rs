//! Type names, built-in structs and constant-buffer packing.

use crate::Sema;
use dxr_diag::Diagnostic;
use dxr_ir::{self as ir, ScalarKind};
use dxr_syntax::ast;

type BuiltinStruct = (&'static str, &'static [(&'static str, ScalarKind, u8)]);

/// Structs HLSL predefines for ray tracing, registered first in every module (fact sheet §7).
pub static BUILTIN_STRUCTS: &[BuiltinStruct] = &[
    (
        "RayDesc",
        &[
            ("Origin", ScalarKind::Float, 3),
            ("TMin", ScalarKind::Float, 1),
            ("Direction", ScalarKind::Float, 3),
            ("TMax", ScalarKind::Float, 1),
        ],
    ),
    (
        "BuiltInTriangleIntersectionAttributes",
        &[("barycentrics", ScalarKind::Float, 2)],
    ),
];

/// The struct id of `RayDesc`.
pub const RAY_DESC: ir::StructId = ir::StructId(0);

/// Parses a scalar, vector or matrix type name: `(kind, rows, cols)` with rows = 0 for
/// scalars and vectors.
impl Sema<'_> {
    fn is_template_type(&self, name: &str) -> bool {
        self.scoped_names(name.trim_start_matches("::"))
            .iter()
            .any(|n| self.template_names.contains(n))
    }
}

/// Why a scalar type family (with its vector and matrix forms) is rejected.
fn unsupported_scalar(name: &str, sixteen_bit_types: bool) -> Option<&'static str> {
    // `double3`, `int64_t2x2`: the scalar name without vector or matrix dimensions.
    let base = name.trim_end_matches(|c: char| c.is_ascii_digit() || c == 'x');
    match base {
        "float16_t" | "int16_t" | "uint16_t" => Some(
            "explicit 16-bit types (SM 6.2 with -enable-16bit-types) are not supported yet; half, min16float, min16int and min16uint compile as 32-bit types without -enable-16bit-types",
        ),
        // With -enable-16bit-types `half` is a 16-bit float: running it as 32 bits would give
        // other results than the GPU.
        "half" if sixteen_bit_types => Some(
            "with -enable-16bit-types `half` is a 16-bit float (SM 6.2), which dxr-run does not run yet; without the flag `half` is a 32-bit float, as in DXC",
        ),
        _ => None,
    }
}

fn numeric_type(name: &str) -> Option<(ScalarKind, u8, u8)> {
    const SCALARS: &[(&str, ScalarKind)] = &[
        ("bool", ScalarKind::Bool),
        ("int", ScalarKind::Int),
        ("int32_t", ScalarKind::Int),
        ("min16int", ScalarKind::Int),
        ("min12int", ScalarKind::Int),
        ("uint", ScalarKind::Uint),
        ("uint32_t", ScalarKind::Uint),
        ("dword", ScalarKind::Uint),
        ("min16uint", ScalarKind::Uint),
        ("float", ScalarKind::Float),
        ("float32_t", ScalarKind::Float),
        // 16-bit types are 32-bit unless 16-bit types are enabled, as in DXC.
        ("half", ScalarKind::Float),
        ("min16float", ScalarKind::Float),
        ("min10float", ScalarKind::Float),
        ("double", ScalarKind::Double),
        ("float64_t", ScalarKind::Double),
        ("int64_t", ScalarKind::Int64),
        ("uint64_t", ScalarKind::Uint64),
    ];
    // Longest prefix first, so that `uint` is not read as `u` + `int`.
    let mut best: Option<(&str, ScalarKind)> = None;
    for (s, k) in SCALARS {
        if name.starts_with(s) && best.is_none_or(|(b, _)| s.len() > b.len()) {
            best = Some((s, *k));
        }
    }
    let (prefix, kind) = best?;
    let rest = &name.as_bytes()[prefix.len()..];
    let dim = |c: u8| (b'1'..=b'4').contains(&c).then_some(c - b'0');
    match rest {
        [] => Some((kind, 0, 1)),
        [n] => Some((kind, 0, dim(*n)?)),
        [r, b'x', c] => Some((kind, dim(*r)?, dim(*c)?)),
        _ => None,
    }
}

impl Sema<'_> {
    /// Resolves a written type, reporting unknown or unsupported types.
    pub(crate) fn resolve_type(&mut self, t: &ast::TypeRef) -> Option<ir::Type> {
        let name = t.name.name.as_str();
        if matches!(name, "RAY_FLAG" | "COMMITTED_STATUS" | "CANDIDATE_TYPE") && t.args.is_empty() {
            // DXC's enums of the ray-tracing constants, whose values are `uint`s.
            return Some(ir::Type::UINT);
        }
        if let Some(why) = unsupported_scalar(name, self.sixteen_bit_types) {
            self.error(
                Diagnostic::error("E0211", t.span, format!("`{name}` is not supported yet"))
                    .with_label("type outside the supported subset")
                    .with_note(why),
            );
            return None;
        }
        if let Some((kind, rows, cols)) = numeric_type(name) {
            if !t.args.is_empty() {
                self.error(
                    Diagnostic::error(
                        "E0210",
                        t.span,
                        format!("`{name}` takes no template arguments"),
                    )
                    .with_label("unexpected `<…>`"),
                );
                return None;
            }
            if rows > 0 {
                return Some(ir::Type::Matrix(kind, rows, cols));
            }
            return Some(ir::Type::vec(kind, cols));
        }
        if self.is_template_type(name) {
            // A template declaration, already reported.
            return None;
        }
        match name {
            "void" => return Some(ir::Type::Void),
            "matrix" if t.args.is_empty() => {
                return Some(ir::Type::Matrix(ScalarKind::Float, 4, 4));
            }
            "vector" if t.args.is_empty() => return Some(ir::Type::vec(ScalarKind::Float, 4)),
            "matrix" => {
                return match t.args.as_slice() {
                    [ast::TemplateArg::Type(inner), ast::TemplateArg::Expr(r), ast::TemplateArg::Expr(c)] =>
                    {
                        let inner = self.resolve_type(inner)?;
                        let r = self.const_u32(r)?;
                        let c = self.const_u32(c)?;
                        match inner {
                            ir::Type::Scalar(k) if (1..=4).contains(&r) && (1..=4).contains(&c) => {
                                Some(ir::Type::Matrix(k, r as u8, c as u8))
                            }
                            _ => {
                                self.error(
                                    Diagnostic::error(
                                        "E0210",
                                        t.span,
                                        "`matrix<T, R, C>` needs a scalar T and R, C from 1 to 4",
                                    )
                                    .with_label("invalid matrix type"),
                                );
                                None
                            }
                        }
                    }
                    _ => {
                        self.error(
                            Diagnostic::error("E0210", t.span, "`matrix` takes `<T, R, C>`")
                                .with_label("invalid matrix type"),
                        );
                        None
                    }
                };
            }
            "RaytracingAccelerationStructure" => {
                return Some(ir::Type::Resource(ir::ResourceType::AccelerationStructure))
            }
            "vector" => {
                return match t.args.as_slice() {
                    [ast::TemplateArg::Type(inner), ast::TemplateArg::Expr(n)] => {
                        let inner = self.resolve_type(inner)?;
                        let n = self.const_u32(n)?;
                        match (inner, n) {
                            (ir::Type::Scalar(k), 1..=4) => Some(ir::Type::vec(k, n as u8)),
                            _ => {
                                self.error(
                                    Diagnostic::error(
                                        "E0210",
                                        t.span,
                                        "`vector<T, N>` needs a scalar T and N from 1 to 4",
                                    )
                                    .with_label("invalid vector type"),
                                );
                                None
                            }
                        }
                    }
                    _ => {
                        self.error(
                            Diagnostic::error("E0210", t.span, "`vector` takes `<T, N>`")
                                .with_label("invalid vector type"),
                        );
                        None
                    }
                };
            }
            "RayQuery" => {
                // SM 6.9's second argument, the RAYQUERY_FLAGs, rides above the ray flags.
                let (flags, query_flags) = match t.args.as_slice() {
                    [ast::TemplateArg::Expr(f)] => (self.const_u32(f)?, 0),
                    [ast::TemplateArg::Expr(f), ast::TemplateArg::Expr(q)] => {
                        (self.const_u32(f)?, self.const_u32(q)?)
                    }
                    _ => {
                        self.error(
                            Diagnostic::error(
                                "E0210",
                                t.span,
                                "`RayQuery` takes constant ray flags: `RayQuery<RAY_FLAG_NONE>`",
                            )
                            .with_label("invalid RayQuery type"),
                        );
                        return None;
                    }
                };
                if flags & dxr_abi::ray_flags::SKIP_CLOSEST_HIT_SHADER != 0 {
                    self.error(
                        Diagnostic::error(
                            "E0403",
                            t.span,
                            "RAY_FLAG_SKIP_CLOSEST_HIT_SHADER is not allowed in a RayQuery",
                        )
                        .with_label("inline ray tracing runs no closest-hit shader"),
                    );
                    return None;
                }
                if let Some(why) = dxr_abi::ray_flags::invalid_combination(flags) {
                    self.error(
                        Diagnostic::error(
                            "E0401",
                            t.span,
                            format!("invalid ray flags 0x{flags:03X}: {why}"),
                        )
                        .with_label("DXR leaves this combination undefined"),
                    );
                }
                if query_flags > 0x3 {
                    self.error(
                        Diagnostic::error(
                            "E0401",
                            t.span,
                            format!("RayQuery flags 0x{query_flags:X}: only RAYQUERY_FLAG_ALLOW_OPACITY_MICROMAPS (0x1) and RAYQUERY_FLAG_ALLOW_CLUSTERED_GEOMETRY (0x2) exist"),
                        )
                        .with_label("unknown RAYQUERY_FLAG"),
                    );
                }
                return Some(ir::Type::RayQuery(flags | (query_flags & 0x3) << 16));
            }
            "SamplerState" | "SamplerComparisonState" => {
                return Some(ir::Type::Resource(ir::ResourceType::Sampler))
            }
            "ByteAddressBuffer" | "RWByteAddressBuffer" => {
                return Some(ir::Type::Resource(ir::ResourceType::ByteAddress {
                    writable: name.starts_with("RW"),
                }))
            }
            "StructuredBuffer"
            | "RWStructuredBuffer"
            | "Buffer"
            | "RWBuffer"
            | "AppendStructuredBuffer"
            | "ConsumeStructuredBuffer" => {
                let structured = name.contains("Structured");
                let stream = match name {
                    "AppendStructuredBuffer" => ir::Stream::Append,
                    "ConsumeStructuredBuffer" => ir::Stream::Consume,
                    _ => ir::Stream::Indexed,
                };
                let elem = match t.args.as_slice() {
                    [ast::TemplateArg::Type(inner)] => self.resolve_type(inner)?,
                    [] if !structured => ir::Type::vec(ScalarKind::Float, 4),
                    _ => {
                        self.error(
                            Diagnostic::error(
                                "E0210",
                                t.span,
                                format!("`{name}` takes one element type"),
                            )
                            .with_label("invalid buffer type"),
                        );
                        return None;
                    }
                };
                if !structured && self.module.contains_64bit(&elem) {
                    self.error(
                        Diagnostic::error(
                            "E0211",
                            t.span,
                            format!("64-bit elements in `{name}` are not supported yet"),
                        )
                        .with_label("64-bit element type")
                        .with_note("typed buffers hold 32-bit formats here; a StructuredBuffer takes 64-bit elements"),
                    );
                    return None;
                }
                if self.forbid_hit_object(&elem, "a buffer element", t.span) {
                    return None;
                }
                let ok = if structured {
                    elem.is_value() || self.is_numeric_aggregate(&elem)
                } else {
                    matches!(elem, ir::Type::Scalar(_) | ir::Type::Vector(..))
                };
                if !ok {
                    self.error(
                        Diagnostic::error(
                            "E0210",
                            t.span,
                            format!(
                                "`{name}` elements must be numeric{}",
                                if structured {
                                    " (scalars, vectors, matrices, or structs and arrays of them)"
                                } else {
                                    " scalars or vectors"
                                }
                            ),
                        )
                        .with_label("invalid element type"),
                    );
                    return None;
                }
                // D3D12's limit on a structured buffer's stride; it also keeps every
                // element read through a null descriptor inside the runtime's zero page.
                let bytes = self.module.size_of(&elem);
                if bytes > MAX_STRUCTURED_STRIDE {
                    self.error(
                        Diagnostic::error(
                            "E0255",
                            t.span,
                            format!(
                                "`{}` elements are {bytes} bytes; a structured buffer's stride \
                                 is at most {MAX_STRUCTURED_STRIDE}",
                                self.module.type_name(&elem)
                            ),
                        )
                        .with_label("element too large")
                        .with_note("D3D12 limits StructureByteStride to 2048 bytes"),
                    );
                    return None;
                }
                return Some(ir::Type::Resource(ir::ResourceType::Buffer {
                    elem: Box::new(elem),
                    // Both stream kinds write (their counter, and Append its elements).
                    writable: name.starts_with("RW") || stream != ir::Stream::Indexed,
                    structured,
                    stream,
                }));
            }
            "RWTexture2D" | "Texture2D" | "Texture1D" | "Texture2DArray" | "Texture3D"
            | "TextureCube" | "RWTexture1D" | "RWTexture2DArray" | "RWTexture3D"
            | "Texture1DArray" | "TextureCubeArray" | "RWTexture1DArray" | "Texture2DMS" => {
                let texel = match t.args.as_slice() {
                    [ast::TemplateArg::Type(inner)] => self.resolve_type(inner)?,
                    [] => ir::Type::vec(ScalarKind::Float, 4),
                    _ => {
                        self.error(
                            Diagnostic::error(
                                "E0210",
                                t.span,
                                format!("`{name}` takes one texel type"),
                            )
                            .with_label("invalid texture type"),
                        );
                        return None;
                    }
                };
                return match texel {
                    ir::Type::Scalar(k) | ir::Type::Vector(k, _)
                        if k != ScalarKind::Bool && !k.is_64bit() =>
                    {
                        let n = texel.components().unwrap_or(1);
                        let rw = name.starts_with("RW");
                        let shape = dxr_abi::TextureShape::ALL
                            .into_iter()
                            .find(|s| s.hlsl() == name.trim_start_matches("RW"));
                        Some(ir::Type::Resource(match (name, shape) {
                            (_, Some(shape)) => ir::ResourceType::Texture(shape, k, n, rw),
                            ("Texture2D", _) => ir::ResourceType::Texture2D(k, n),
                            _ => ir::ResourceType::RwTexture2D(k, n),
                        }))
                    }
                    _ => {
                        self.error(
                            Diagnostic::error(
                                "E0210",
                                t.span,
                                "a texture's texel type must be a float, int or uint scalar or vector",
                            )
                            .with_label("invalid texel type"),
                        );
                        None
                    }
                };
            }
            _ => {}
        }
        if let Some((qname, tmpl)) = self.lookup_struct_template(name) {
            if t.args.len() != tmpl.params.len() {
                self.error(
                    Diagnostic::error(
                        "E0246",
                        t.span,
                        format!(
                            "`{name}` takes {} template argument{}, found {}",
                            tmpl.params.len(),
                            if tmpl.params.len() == 1 { "" } else { "s" },
                            t.args.len()
                        ),
                    )
                    .with_label("template arguments"),
                );
                return None;
            }
            let mut args = Vec::new();
            for (a, is_const) in t.args.iter().zip(&tmpl.consts) {
                args.push(self.template_arg(a, *is_const)?);
            }
            return self.instantiate_struct(&qname, &tmpl, args);
        }
        if let Some(ty) = self.lookup_type(name) {
            return Some(ty);
        }
        if self.ser_name(name) == Some("HitObject") {
            if !t.args.is_empty() {
                self.error(
                    Diagnostic::error(
                        "E0210",
                        t.span,
                        "`dx::HitObject` takes no template arguments",
                    )
                    .with_label("unexpected `<…>`"),
                );
                return None;
            }
            self.require_sm69("dx::HitObject", t.span);
            return Some(ir::Type::Struct(self.hit_object_struct()));
        }
        if self
            .scoped_names(name.trim_start_matches("::"))
            .iter()
            .any(|n| self.interfaces.contains_key(n))
        {
            self.error(
                Diagnostic::error(
                    "E0211",
                    t.span,
                    format!("values of interface type `{name}` are not supported yet"),
                )
                .with_label("interface type")
                .with_note(
                    "an interface constrains the structs that derive from it; use the struct type",
                ),
            );
            return None;
        }
        if dxr_syntax::OBJECT_TYPES.contains(&name) {
            return self.unsupported(t, &format!("`{name}`"));
        }
        self.unknown_type(&t.name);
        None
    }

    /// Structs and arrays made of numeric values only.
    pub(crate) fn is_numeric_aggregate(&self, t: &ir::Type) -> bool {
        match t {
            // Made of numbers, but not data to share (E0257 says where).
            ir::Type::Struct(s) if Some(*s) == self.hit_object => false,
            ir::Type::Scalar(_) | ir::Type::Vector(..) | ir::Type::Matrix(..) => true,
            ir::Type::Array(e, _) => self.is_numeric_aggregate(e),
            ir::Type::Struct(s) => self
                .module
                .struct_def(*s)
                .fields
                .iter()
                .all(|(_, f)| self.is_numeric_aggregate(f)),
            _ => false,
        }
    }

    fn unsupported(&mut self, t: &ast::TypeRef, what: &str) -> Option<ir::Type> {
        self.error(
            Diagnostic::error("E0211", t.span, format!("{what} is not supported yet"))
                .with_label("unsupported type")
                .with_note("spec/hlsl-subset.md lists what is supported"),
        );
        None
    }
}

/// Offsets of scalar/vector members laid out in one cbuffer, for tools that build cbuffer data.
pub fn cbuffer_layout(members: &[ir::Type]) -> Vec<u32> {
    let mut offset: u32 = 0;
    members
        .iter()
        .map(|t| {
            let (size, row) = ir::Module::default()
                .cbuffer_size(t, false)
                .unwrap_or((16, true));
            offset = ir::cbuffer_place(offset.next_multiple_of(ir::cbuffer_align(t)), size, row);
            let o = offset;
            offset += size;
            o
        })
        .collect()
}

/// D3D12's largest `StructureByteStride` (D3D12_REQ_MULTI_ELEMENT_STRUCTURE_SIZE_IN_BYTES).
pub(crate) const MAX_STRUCTURED_STRIDE: u32 = 2048;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numeric_names() {
        assert_eq!(numeric_type("uint2"), Some((ScalarKind::Uint, 0, 2)));
        assert_eq!(numeric_type("float"), Some((ScalarKind::Float, 0, 1)));
        assert_eq!(numeric_type("float3x4"), Some((ScalarKind::Float, 3, 4)));
        assert_eq!(numeric_type("int5"), None);
        assert_eq!(numeric_type("half4"), Some((ScalarKind::Float, 0, 4)));
    }

    #[test]
    fn cbuffer_packing_never_straddles_rows() {
        let f = |n| ir::Type::vec(ScalarKind::Float, n);
        // float3 wsCamPos; float3 U, V, W;  → 0, 16, 32, 48
        assert_eq!(
            cbuffer_layout(&[f(3), f(3), f(3), f(3)]),
            vec![0, 16, 32, 48]
        );
        // float a; float3 b; → 0, 4 (fits in the first row)
        assert_eq!(cbuffer_layout(&[f(1), f(3)]), vec![0, 4]);
        // float2 a; float3 b; → 0, 16
        assert_eq!(cbuffer_layout(&[f(2), f(3)]), vec![0, 16]);
    }
}

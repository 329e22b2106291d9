//! Name lookup through scopes and namespaces, and the "cannot find" diagnostics.

use super::*;

impl<'a> Sema<'a> {
    /// `name` in the current namespace.
    pub(super) fn qualify(&self, name: &str) -> String {
        if self.cur_ns.is_empty() {
            name.to_string()
        } else {
            format!("{}::{name}", self.cur_ns)
        }
    }

    /// The names `name` may stand for from the current namespace, innermost first.
    pub(super) fn scoped_names(&self, name: &str) -> Vec<String> {
        let mut out = Vec::new();
        let mut ns = self.cur_ns.as_str();
        loop {
            if ns.is_empty() {
                out.push(name.to_string());
                for u in &self.using_namespaces {
                    out.push(format!("{u}::{name}"));
                }
                return out;
            }
            out.push(format!("{ns}::{name}"));
            ns = ns.rsplit_once("::").map(|(a, _)| a).unwrap_or("");
        }
    }

    pub(super) fn lookup_global(&self, name: &str) -> Option<GlobalName> {
        self.scoped_names(name)
            .iter()
            .find_map(|n| self.globals.get(n).cloned())
    }

    pub(super) fn lookup_type(&self, name: &str) -> Option<ir::Type> {
        self.scoped_names(name)
            .iter()
            .find_map(|n| self.types.get(n).cloned())
    }

    pub(super) fn lookup_functions(&self, name: &str) -> Option<Vec<ir::FuncId>> {
        self.scoped_names(name)
            .iter()
            .find_map(|n| self.functions.get(n).cloned())
    }

    /// Type names for "did you mean": the file's own first, then built-ins by how often DXR
    /// shaders use them, then the rest.
    pub(super) fn all_type_names(&self) -> Vec<String> {
        const COMMON: &[&str] = &[
            "RWTexture2D",
            "Texture2D",
            "RaytracingAccelerationStructure",
            "RayDesc",
            "BuiltInTriangleIntersectionAttributes",
            "StructuredBuffer",
            "RWStructuredBuffer",
            "AppendStructuredBuffer",
            "ConsumeStructuredBuffer",
            "ByteAddressBuffer",
            "RWByteAddressBuffer",
            "SamplerState",
            "ConstantBuffer",
            "float4",
            "float3",
            "float2",
            "float",
            "uint",
            "uint2",
            "uint3",
            "uint4",
            "int",
            "int2",
            "int3",
            "int4",
            "bool",
            "half",
            "double",
        ];
        let mut user: Vec<String> = self.types.keys().cloned().collect();
        user.sort();
        let mut names = user;
        names.extend(COMMON.iter().map(|s| s.to_string()));
        names.extend(dxr_syntax::OBJECT_TYPES.iter().map(|s| s.to_string()));
        for s in ["bool", "int", "uint", "float", "half", "double"] {
            for n in 1..=4 {
                names.push(format!("{s}{n}"));
            }
        }
        let mut seen = std::collections::HashSet::new();
        names.retain(|n| seen.insert(n.clone()));
        names
    }

    pub(super) fn unknown_type(&mut self, name: &ast::Ident) {
        if self.not_supported_yet(name) {
            return;
        }
        let names = self.all_type_names();
        let hint = suggest(&name.name, names.iter().map(|s| s.as_str()));
        self.error(
            Diagnostic::error("E0201", name.span, format!("unknown type `{}`", name.name))
                .with_label("not a type in scope")
                .with_suggestion(hint),
        );
    }

    /// Looks up a module-scope name, reporting "cannot find" with a suggestion.
    pub(super) fn unknown_name(&mut self, ident: &ast::Ident, visible: Vec<String>) {
        if self.not_supported_yet(ident) {
            return;
        }
        let mut candidates = visible;
        candidates.extend(self.globals.keys().cloned());
        candidates.extend(self.functions.keys().cloned());
        candidates.sort();
        candidates.dedup();
        let hint = suggest(&ident.name, candidates.iter().map(|s| s.as_str()));
        self.error(
            Diagnostic::error(
                "E0200",
                ident.span,
                format!("cannot find `{}` in this scope", ident.name),
            )
            .with_label("not declared")
            .with_suggestion(hint),
        );
    }

    /// Names of features that dxr-run does not implement yet: an E0211 that says which
    /// feature, instead of "unknown".
    fn not_supported_yet(&mut self, name: &ast::Ident) -> bool {
        let n = name.name.as_str();
        let (what, why) = if matches!(n, "ResourceDescriptorHeap" | "SamplerDescriptorHeap") {
            (
                "bindless descriptor heaps",
                "SM 6.6 heaps are read as the initializer of a resource variable (`Texture2D t = ResourceDescriptorHeap[i];`), not yet elsewhere (as a `ConstantBuffer<T>`, in a cast or an expression)",
            )
        } else {
            return false;
        };
        self.error(
            Diagnostic::error("E0211", name.span, format!("`{n}` is not supported yet"))
                .with_label(what)
                .with_note(why),
        );
        true
    }
}

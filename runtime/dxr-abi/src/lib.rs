//! The contract between JIT-compiled shader code and the CPU runtime.
//!
//! This crate is data and layouts only: shader stages, the single table of DXR intrinsics and the
//! stages that may call them, the `#[repr(C)]` structures JIT code reads and writes, and the host
//! function table through which JIT code calls back into the runtime. Both the compiler (for static
//! stage checks and code generation) and the runtime (for dynamic enforcement and for filling the
//! host table) read it, so the two halves cannot disagree about a layout or a rule. The one
//! piece of logic beyond tables is [`printf`]'s format parser, for the same reason.

#![deny(missing_docs)]

mod hit_object;
mod intrinsics;
mod layout;
mod methods;
pub mod printf;
mod reflect;
mod values;

pub use hit_object::*;
pub use intrinsics::*;
pub use layout::*;
pub use methods::*;
pub use reflect::*;
pub use values::*;

/// Bumped whenever a layout or a host function signature in this crate changes.
pub const ABI_VERSION: u32 = 17;

/// A DXR shader stage, as named by `[shader("…")]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(u32)]
pub enum Stage {
    /// `raygeneration`
    RayGeneration = 0,
    /// `intersection`
    Intersection = 1,
    /// `anyhit`
    AnyHit = 2,
    /// `closesthit`
    ClosestHit = 3,
    /// `miss`
    Miss = 4,
    /// `callable`
    Callable = 5,
    /// `compute` (`[numthreads(x, y, z)]`): not a ray-tracing stage, but inline ray tracing and
    /// the math intrinsics are available in it.
    Compute = 6,
}

impl Stage {
    /// Every stage, in table order.
    pub const ALL: [Stage; 7] = [
        Stage::RayGeneration,
        Stage::Intersection,
        Stage::AnyHit,
        Stage::ClosestHit,
        Stage::Miss,
        Stage::Callable,
        Stage::Compute,
    ];

    /// The string used in `[shader("…")]`.
    pub fn attribute_name(self) -> &'static str {
        match self {
            Stage::RayGeneration => "raygeneration",
            Stage::Intersection => "intersection",
            Stage::AnyHit => "anyhit",
            Stage::ClosestHit => "closesthit",
            Stage::Miss => "miss",
            Stage::Callable => "callable",
            Stage::Compute => "compute",
        }
    }

    /// The stage named by a `[shader("…")]` string (exact, lower case, as DXC requires).
    pub fn from_attribute_name(name: &str) -> Option<Stage> {
        Stage::ALL.into_iter().find(|s| s.attribute_name() == name)
    }

    /// The short abbreviation used in tables (RG, IS, AH, CH, MS, CL, CS).
    pub fn abbreviation(self) -> &'static str {
        match self {
            Stage::RayGeneration => "RG",
            Stage::Intersection => "IS",
            Stage::AnyHit => "AH",
            Stage::ClosestHit => "CH",
            Stage::Miss => "MS",
            Stage::Callable => "CL",
            Stage::Compute => "CS",
        }
    }

    /// The stage for a raw `u32` stored in an [`InvocationCtx`].
    pub fn from_u32(v: u32) -> Option<Stage> {
        Stage::ALL.get(v as usize).copied()
    }
}

impl std::fmt::Display for Stage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.attribute_name())
    }
}

/// A set of stages.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct StageMask(pub u8);

impl StageMask {
    /// No stage.
    pub const NONE: StageMask = StageMask(0);
    /// Every stage.
    pub const ALL: StageMask = StageMask(0b111_1111);
    /// The six ray-tracing stages (not compute).
    pub const RAY_TRACING: StageMask = StageMask(0b11_1111);

    /// The mask holding exactly `stages`.
    pub const fn of(stages: &[Stage]) -> StageMask {
        let mut bits = 0u8;
        let mut i = 0;
        while i < stages.len() {
            bits |= 1 << stages[i] as u8;
            i += 1;
        }
        StageMask(bits)
    }

    /// Whether `stage` is in the set.
    pub const fn contains(self, stage: Stage) -> bool {
        self.0 & (1 << stage as u8) != 0
    }

    /// The stages in the set, in table order.
    pub fn stages(self) -> impl Iterator<Item = Stage> {
        Stage::ALL.into_iter().filter(move |s| self.contains(*s))
    }
}

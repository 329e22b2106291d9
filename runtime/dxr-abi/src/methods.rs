//! The one table of texture and buffer methods: which resource classes have each, and whether
//! it is supported, needs derivatives (which no ray-tracing stage has) or is outside the subset.
//! The compiler's method lowering matches [`ResourceMethod`] and its "did you mean" hints read
//! this table.

/// Resource classes, as bits of a [`ResourceClasses`] mask.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct ResourceClasses(pub u16);

impl ResourceClasses {
    /// `Buffer<T>`, `RWBuffer<T>`, `StructuredBuffer<T>`, `RWStructuredBuffer<T>`.
    pub const BUFFER: ResourceClasses = ResourceClasses(1 << 0);
    /// `RWStructuredBuffer<T>` (its hidden counter).
    pub const RW_STRUCTURED: ResourceClasses = ResourceClasses(1 << 1);
    /// `AppendStructuredBuffer<T>`.
    pub const APPEND: ResourceClasses = ResourceClasses(1 << 2);
    /// `ConsumeStructuredBuffer<T>`.
    pub const CONSUME: ResourceClasses = ResourceClasses(1 << 3);
    /// `ByteAddressBuffer`.
    pub const BYTE_ADDRESS: ResourceClasses = ResourceClasses(1 << 4);
    /// `RWByteAddressBuffer`.
    pub const RW_BYTE_ADDRESS: ResourceClasses = ResourceClasses(1 << 5);
    /// `Texture2D<T>`.
    pub const TEXTURE_2D: ResourceClasses = ResourceClasses(1 << 6);
    /// `RWTexture1D/2D/2DArray/3D<T>` and the other writable textures.
    pub const RW_TEXTURE: ResourceClasses = ResourceClasses(1 << 7);
    /// `Texture1D`, `Texture1DArray`, `Texture2DArray`, `Texture3D` (sampled, not 2D).
    pub const TEXTURE_LAYERED: ResourceClasses = ResourceClasses(1 << 8);
    /// `TextureCube`, `TextureCubeArray`.
    pub const TEXTURE_CUBE: ResourceClasses = ResourceClasses(1 << 9);
    /// `SamplerState`, `RaytracingAccelerationStructure`: no methods.
    pub const NONE: ResourceClasses = ResourceClasses(0);

    const fn or(self, other: ResourceClasses) -> ResourceClasses {
        ResourceClasses(self.0 | other.0)
    }

    /// Whether the two masks share a class.
    pub const fn intersects(self, other: ResourceClasses) -> bool {
        self.0 & other.0 != 0
    }
}

const BUF: ResourceClasses = ResourceClasses::BUFFER;
const RWS: ResourceClasses = ResourceClasses::RW_STRUCTURED;
const APP: ResourceClasses = ResourceClasses::APPEND;
const CON: ResourceClasses = ResourceClasses::CONSUME;
const BA: ResourceClasses = ResourceClasses::BYTE_ADDRESS;
const RWBA: ResourceClasses = ResourceClasses::RW_BYTE_ADDRESS;
const T2D: ResourceClasses = ResourceClasses::TEXTURE_2D;
const RWT: ResourceClasses = ResourceClasses::RW_TEXTURE;
const TL: ResourceClasses = ResourceClasses::TEXTURE_LAYERED;
const TC: ResourceClasses = ResourceClasses::TEXTURE_CUBE;
const ANY_BA: ResourceClasses = BA.or(RWBA);
const SAMPLED: ResourceClasses = T2D.or(TL).or(TC);
const ANY: ResourceClasses = BUF.or(RWS).or(APP).or(CON).or(ANY_BA).or(SAMPLED).or(RWT);

/// What the project does with a method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MethodSupport {
    /// Lowered.
    Supported,
    /// Needs screen-space derivatives (pixel shaders; compute from SM 6.6): an error in every
    /// stage this project runs (E0243).
    NeedsDerivatives,
    /// An HLSL method outside the supported subset (E0211).
    Unsupported,
}

/// Generates [`ResourceMethod`] and its table from one list.
macro_rules! resource_methods {
    ($( $v:ident: $classes:expr, $support:ident; )*) => {
        /// A texture or buffer method.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum ResourceMethod {
            $(
                #[doc = concat!("`", stringify!($v), "`")]
                $v,
            )*
        }

        impl ResourceMethod {
            /// Every method, in table order.
            pub const ALL: &'static [ResourceMethod] = &[$(ResourceMethod::$v),*];

            /// The HLSL name.
            pub fn name(self) -> &'static str {
                match self {
                    $(ResourceMethod::$v => stringify!($v),)*
                }
            }

            /// The resource classes that have it.
            pub fn classes(self) -> ResourceClasses {
                match self {
                    $(ResourceMethod::$v => $classes,)*
                }
            }

            /// Whether the project lowers it.
            pub fn support(self) -> MethodSupport {
                match self {
                    $(ResourceMethod::$v => MethodSupport::$support,)*
                }
            }
        }
    };
}

resource_methods! {
    Load: BUF.or(ANY_BA).or(T2D).or(RWT).or(TL), Supported;
    Load2: ANY_BA, Supported;
    Load3: ANY_BA, Supported;
    Load4: ANY_BA, Supported;
    Store: RWBA, Supported;
    Store2: RWBA, Supported;
    Store3: RWBA, Supported;
    Store4: RWBA, Supported;
    GetDimensions: ANY, Supported;
    IncrementCounter: RWS, Supported;
    DecrementCounter: RWS, Supported;
    Append: APP, Supported;
    Consume: CON, Supported;
    InterlockedAdd: RWBA, Supported;
    InterlockedMin: RWBA, Supported;
    InterlockedMax: RWBA, Supported;
    InterlockedAnd: RWBA, Supported;
    InterlockedOr: RWBA, Supported;
    InterlockedXor: RWBA, Supported;
    InterlockedExchange: RWBA, Supported;
    InterlockedCompareExchange: RWBA, Supported;
    InterlockedCompareStore: RWBA, Supported;
    SampleLevel: SAMPLED, Supported;
    SampleGrad: SAMPLED, Supported;
    // Sema lowers Gather on `Texture2D` only (E0211 on arrays and cubes).
    Gather: SAMPLED, Supported;
    GatherRed: SAMPLED, Supported;
    GatherGreen: SAMPLED, Supported;
    GatherBlue: SAMPLED, Supported;
    GatherAlpha: SAMPLED, Supported;
    Sample: SAMPLED, NeedsDerivatives;
    SampleBias: SAMPLED, NeedsDerivatives;
    SampleCmp: SAMPLED, NeedsDerivatives;
    GatherCmp: SAMPLED, Supported;
    GatherCmpRed: SAMPLED, Supported;
    GatherCmpGreen: SAMPLED, Supported;
    GatherCmpBlue: SAMPLED, Supported;
    GatherCmpAlpha: SAMPLED, Supported;
    SampleCmpLevelZero: SAMPLED, Supported;
    SampleCmpLevel: SAMPLED, Supported;
    CalculateLevelOfDetail: SAMPLED, NeedsDerivatives;
    CalculateLevelOfDetailUnclamped: SAMPLED, NeedsDerivatives;
    GetSamplePosition: SAMPLED, Unsupported;
    InterlockedAdd64: RWBA, Unsupported;
    InterlockedCompareExchange64: RWBA, Unsupported;
    InterlockedExchange64: RWBA, Unsupported;
    InterlockedCompareExchangeFloatBitwise: RWBA, Unsupported;
    InterlockedExchangeFloat: RWBA, Unsupported;
}

impl ResourceMethod {
    /// The method HLSL calls `name`.
    pub fn from_name(name: &str) -> Option<ResourceMethod> {
        ResourceMethod::ALL
            .iter()
            .copied()
            .find(|m| m.name() == name)
    }

    /// Whether a resource of class `c` has it.
    pub fn on(self, c: ResourceClasses) -> bool {
        self.classes().intersects(c)
    }

    /// The supported methods of class `c`, for "did you mean" hints.
    pub fn supported_on(c: ResourceClasses) -> impl Iterator<Item = ResourceMethod> {
        ResourceMethod::ALL
            .iter()
            .copied()
            .filter(move |m| m.on(c) && m.support() == MethodSupport::Supported)
    }
}

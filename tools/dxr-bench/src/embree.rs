//! The Embree 3 anchor for `dxr-bench scenes` (feature `embree`, linking Debian's
//! `libembree-dev`): the same mesh built at Embree's default MEDIUM quality, and the same rays
//! through `rtcIntersect1`, `rtcIntersect16` (4×4-pixel packets) and `rtcOccluded1`.
//!
//! The few declarations below are written by hand from `embree3/rtcore*.h` (3.13): the crates on
//! crates.io wrap Embree 4, which Debian 12 does not ship, and a benchmark needs only these.

use dxr_scene::{RayInput, TriangleMesh};
use std::ffi::{c_char, c_int, c_uint, c_void};
use std::time::{Duration, Instant};

type RtcDevice = *mut c_void;
type RtcScene = *mut c_void;
type RtcGeometry = *mut c_void;

const GEOMETRY_TYPE_TRIANGLE: c_int = 0;
const BUFFER_TYPE_INDEX: c_int = 0;
const BUFFER_TYPE_VERTEX: c_int = 1;
const FORMAT_UINT3: c_int = 0x5003;
const FORMAT_FLOAT3: c_int = 0x9003;
const BUILD_QUALITY_MEDIUM: c_int = 1;
const INVALID_ID: c_uint = u32::MAX;
/// `RTC_INTERSECT_CONTEXT_FLAG_COHERENT`: what Embree's tutorials set for primary packets.
const CONTEXT_COHERENT: c_int = 1;

/// `struct RTCIntersectContext` with `RTC_MAX_INSTANCE_LEVEL_COUNT` 1 and no `RTC_MIN_WIDTH`.
#[repr(C)]
struct IntersectContext {
    flags: c_int,
    filter: *const c_void,
    inst_id: [c_uint; 1],
}

impl IntersectContext {
    /// `rtcInitIntersectContext`, an inline function of the header.
    fn new(flags: c_int) -> IntersectContext {
        IntersectContext {
            flags,
            filter: std::ptr::null(),
            inst_id: [INVALID_ID],
        }
    }
}

#[repr(C, align(16))]
#[derive(Clone, Copy)]
struct Ray1 {
    org: [f32; 3],
    tnear: f32,
    dir: [f32; 3],
    time: f32,
    tfar: f32,
    mask: c_uint,
    id: c_uint,
    flags: c_uint,
}

#[repr(C, align(16))]
#[derive(Clone, Copy)]
struct Hit1 {
    ng: [f32; 3],
    u: f32,
    v: f32,
    prim_id: c_uint,
    geom_id: c_uint,
    inst_id: [c_uint; 1],
}

#[repr(C)]
#[derive(Clone, Copy)]
struct RayHit1 {
    ray: Ray1,
    hit: Hit1,
}

/// `struct RTCRayHit16`: a ray and its hit in structure-of-arrays form, 64-byte aligned.
#[repr(C, align(64))]
struct RayHit16 {
    org_x: [f32; 16],
    org_y: [f32; 16],
    org_z: [f32; 16],
    tnear: [f32; 16],
    dir_x: [f32; 16],
    dir_y: [f32; 16],
    dir_z: [f32; 16],
    time: [f32; 16],
    tfar: [f32; 16],
    mask: [c_uint; 16],
    id: [c_uint; 16],
    flags: [c_uint; 16],
    ng_x: [f32; 16],
    ng_y: [f32; 16],
    ng_z: [f32; 16],
    u: [f32; 16],
    v: [f32; 16],
    prim_id: [c_uint; 16],
    geom_id: [c_uint; 16],
    inst_id: [c_uint; 16],
}

#[link(name = "embree3")]
extern "C" {
    fn rtcNewDevice(config: *const c_char) -> RtcDevice;
    fn rtcReleaseDevice(device: RtcDevice);
    fn rtcGetDeviceError(device: RtcDevice) -> c_int;
    fn rtcNewScene(device: RtcDevice) -> RtcScene;
    fn rtcReleaseScene(scene: RtcScene);
    fn rtcSetSceneBuildQuality(scene: RtcScene, quality: c_int);
    fn rtcNewGeometry(device: RtcDevice, kind: c_int) -> RtcGeometry;
    fn rtcSetNewGeometryBuffer(
        geometry: RtcGeometry,
        kind: c_int,
        slot: c_uint,
        format: c_int,
        byte_stride: usize,
        item_count: usize,
    ) -> *mut c_void;
    fn rtcCommitGeometry(geometry: RtcGeometry);
    fn rtcAttachGeometry(scene: RtcScene, geometry: RtcGeometry) -> c_uint;
    fn rtcReleaseGeometry(geometry: RtcGeometry);
    fn rtcCommitScene(scene: RtcScene);
    fn rtcIntersect1(scene: RtcScene, context: *mut IntersectContext, rayhit: *mut RayHit1);
    fn rtcIntersect16(
        valid: *const c_int,
        scene: RtcScene,
        context: *mut IntersectContext,
        rayhit: *mut RayHit16,
    );
    fn rtcOccluded1(scene: RtcScene, context: *mut IntersectContext, ray: *mut Ray1);
}

/// An Embree device limited to `threads` build threads, with one committed triangle scene.
pub struct Embree {
    device: RtcDevice,
    scene: RtcScene,
    /// How long `rtcCommitScene` (the BVH build) took.
    pub build: Duration,
}

// Embree's scenes are safe to query from many threads once committed.
unsafe impl Sync for Embree {}

impl Embree {
    /// Builds `mesh` at MEDIUM quality with `threads` threads; `None` (with the device error)
    /// when Embree refuses.
    pub fn new(mesh: &TriangleMesh, threads: usize) -> Result<Embree, String> {
        let config = std::ffi::CString::new(format!("threads={threads}")).expect("no NUL");
        // SAFETY: the calls follow the header's contracts: buffers are filled with exactly the
        // sizes they were created with, and every object is released in `Drop` or here.
        unsafe {
            let device = rtcNewDevice(config.as_ptr());
            if device.is_null() {
                return Err("rtcNewDevice failed".into());
            }
            let scene = rtcNewScene(device);
            rtcSetSceneBuildQuality(scene, BUILD_QUALITY_MEDIUM);
            let geom = rtcNewGeometry(device, GEOMETRY_TYPE_TRIANGLE);
            let n_v = mesh.positions.len();
            let n_t = mesh.indices.len();
            // Embree reads 16 bytes at the last vertex: the buffer it allocates is padded.
            let v = rtcSetNewGeometryBuffer(geom, BUFFER_TYPE_VERTEX, 0, FORMAT_FLOAT3, 12, n_v)
                as *mut [f32; 3];
            let i = rtcSetNewGeometryBuffer(geom, BUFFER_TYPE_INDEX, 0, FORMAT_UINT3, 12, n_t)
                as *mut [u32; 3];
            if v.is_null() || i.is_null() {
                let e = rtcGetDeviceError(device);
                rtcReleaseGeometry(geom);
                rtcReleaseScene(scene);
                rtcReleaseDevice(device);
                return Err(format!("rtcSetNewGeometryBuffer failed (error {e})"));
            }
            std::ptr::copy_nonoverlapping(mesh.positions.as_ptr(), v, n_v);
            std::ptr::copy_nonoverlapping(mesh.indices.as_ptr(), i, n_t);
            rtcCommitGeometry(geom);
            rtcAttachGeometry(scene, geom);
            rtcReleaseGeometry(geom);
            let start = Instant::now();
            rtcCommitScene(scene);
            let build = start.elapsed();
            let e = rtcGetDeviceError(device);
            if e != 0 {
                rtcReleaseScene(scene);
                rtcReleaseDevice(device);
                return Err(format!("rtcCommitScene failed (error {e})"));
            }
            Ok(Embree {
                device,
                scene,
                build,
            })
        }
    }

    fn ray(r: &RayInput) -> Ray1 {
        Ray1 {
            org: r.origin,
            tnear: r.tmin,
            dir: r.direction,
            time: 0.0,
            tfar: r.tmax,
            mask: u32::MAX,
            id: 0,
            flags: 0,
        }
    }

    /// The nearest hit's t along `r`, by `rtcIntersect1`.
    pub fn closest_t(&self, r: &RayInput) -> Option<f32> {
        let mut rh = RayHit1 {
            ray: Embree::ray(r),
            hit: Hit1 {
                ng: [0.0; 3],
                u: 0.0,
                v: 0.0,
                prim_id: INVALID_ID,
                geom_id: INVALID_ID,
                inst_id: [INVALID_ID],
            },
        };
        let mut ctx = IntersectContext::new(0);
        // SAFETY: a committed scene; `rh` is a valid, aligned RTCRayHit.
        unsafe { rtcIntersect1(self.scene, &mut ctx, &mut rh) };
        (rh.hit.geom_id != INVALID_ID).then_some(rh.ray.tfar)
    }

    /// The nearest hits of up to 16 rays as one packet (`rtcIntersect16`, coherent context);
    /// returns how many of them hit.
    pub fn closest_16(&self, rays: &[RayInput]) -> usize {
        assert!(rays.len() <= 16);
        // SAFETY: all-zero is a valid RayHit16 (plain numbers).
        let mut p: RayHit16 = unsafe { std::mem::zeroed() };
        let mut valid = [0 as c_int; 16];
        for (k, r) in rays.iter().enumerate() {
            valid[k] = -1;
            [p.org_x[k], p.org_y[k], p.org_z[k]] = r.origin;
            [p.dir_x[k], p.dir_y[k], p.dir_z[k]] = r.direction;
            p.tnear[k] = r.tmin;
            p.tfar[k] = r.tmax;
            p.mask[k] = u32::MAX;
            p.geom_id[k] = INVALID_ID;
            p.inst_id[k] = INVALID_ID;
        }
        let mut ctx = IntersectContext::new(CONTEXT_COHERENT);
        // SAFETY: a committed scene; `p` is a valid, 64-byte aligned RTCRayHit16.
        unsafe { rtcIntersect16(valid.as_ptr(), self.scene, &mut ctx, &mut p) };
        (0..rays.len())
            .filter(|&k| p.geom_id[k] != INVALID_ID)
            .count()
    }

    /// Whether anything lies along `r`, by `rtcOccluded1`.
    pub fn occluded(&self, r: &RayInput) -> bool {
        let mut ray = Embree::ray(r);
        let mut ctx = IntersectContext::new(0);
        // SAFETY: a committed scene; `ray` is a valid, aligned RTCRay.
        unsafe { rtcOccluded1(self.scene, &mut ctx, &mut ray) };
        ray.tfar == f32::NEG_INFINITY
    }
}

impl Drop for Embree {
    fn drop(&mut self) {
        // SAFETY: both were created by `new` and are released once.
        unsafe {
            rtcReleaseScene(self.scene);
            rtcReleaseDevice(self.device);
        }
    }
}

//! Prefetch hints for the dependent walks over trees (the BVH conversion, the packet walk):
//! they change nothing but when cache lines arrive, and are no-ops off x86-64.

/// Starts loading every cache line of `v[i]`, if it exists.
#[inline(always)]
pub(crate) fn item<T>(v: &[T], i: usize) {
    if let Some(x) = v.get(i..i + 1) {
        lines(x);
    }
}

/// Starts loading every cache line of `v`: its first byte, every 64th after it and its last
/// (which only a value larger than its alignment can have on another line).
#[inline(always)]
pub(crate) fn lines<T>(v: &[T]) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        let size = std::mem::size_of_val(v);
        let p = v.as_ptr() as *const i8;
        // SAFETY: prefetching has no effect on memory; every address is within `v`.
        unsafe {
            let mut off = 0;
            while off < size {
                _mm_prefetch::<_MM_HINT_T0>(p.add(off));
                off += 64;
            }
            if v.len() > 1 || std::mem::size_of::<T>() > std::mem::align_of::<T>() {
                _mm_prefetch::<_MM_HINT_T0>(p.add(size - 1));
            }
        }
    }
}

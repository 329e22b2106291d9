//! FNV-1a 64: the one hash the project's files and shards are named by. It is written out
//! because its values are a format (a file's check shard, a render shard's run): they may never
//! change between versions or platforms, which no hasher of the standard library promises.

/// An FNV-1a 64 state.
pub(crate) struct Fnv1a(u64);

impl Fnv1a {
    pub(crate) fn new() -> Fnv1a {
        Fnv1a(0xcbf2_9ce4_8422_2325)
    }

    pub(crate) fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 ^= *b as u64;
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }

    pub(crate) fn finish(&self) -> u64 {
        self.0
    }
}

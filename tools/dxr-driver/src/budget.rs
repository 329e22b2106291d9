//! The memory budget: every large allocation a run makes for the user (the output texture,
//! buffers, tables) is checked against it first, so an absurd size is an error naming what
//! asked for it instead of an allocator abort.

use crate::RunError;

/// Bytes a run may still allocate.
#[derive(Debug)]
pub struct Budget {
    limit: u64,
    used: u64,
}

/// The default limit: half the machine's physical memory (or 4 GiB when it cannot be read).
pub fn default_memory_limit() -> u64 {
    let total = std::fs::read_to_string("/proc/meminfo").ok().and_then(|s| {
        s.lines()
            .find_map(|l| l.strip_prefix("MemTotal:"))
            .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
            .map(|kb| kb * 1024)
    });
    total.map_or(4 << 30, |t| t / 2)
}

/// `n` bytes in GiB or MiB, for messages.
pub fn human(n: u64) -> String {
    if n >= 1 << 30 {
        format!("{:.1} GiB", n as f64 / (1u64 << 30) as f64)
    } else if n >= 1 << 20 {
        format!("{:.1} MiB", n as f64 / (1u64 << 20) as f64)
    } else {
        format!("{:.1} KiB", n as f64 / 1024.0)
    }
}

impl Budget {
    /// A budget of `limit` bytes.
    pub fn new(limit: u64) -> Budget {
        Budget { limit, used: 0 }
    }

    /// Reserves `count × size` bytes for `what` (checked arithmetic: an overflow is over the
    /// limit too).
    pub fn take(&mut self, what: &str, count: u64, size: u64) -> Result<(), RunError> {
        let bytes = count.saturating_mul(size);
        match self.used.checked_add(bytes) {
            Some(total) if total <= self.limit => {
                self.used = total;
                Ok(())
            }
            _ => Err(RunError::RunFile(format!(
                "{what} needs {} ({count} × {size} bytes), over the memory limit of {} ({} already in use; raise it with --memory-limit)",
                human(bytes),
                human(self.limit),
                human(self.used)
            ))),
        }
    }
}

//! CPU state that the dense kernels leave behind, and how many worker threads to start.

use faer::Par;

/// The worker threads to start for `asked` (0: one per core): never more than the
/// machine's cores, since the work is CPU-bound; thousands of threads had made a 0.3 s
/// solve run for ever.
pub fn worker_threads(asked: usize) -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    if asked == 0 { cores } else { asked.min(cores) }
}

/// The memory (bytes) the operating system says a new allocation can take without
/// swapping: `MemAvailable` of `/proc/meminfo` on Linux; `None` where it is not known
/// (then no allocation is refused in advance).
pub fn available_memory_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    kib.checked_mul(1024)
}

/// Clears the upper halves of the vector registers of every thread that may have run
/// faer's kernels, when dropped.
///
/// faer's matrix kernels use AVX-512 where the CPU has it and return without
/// `vzeroupper`. On Intel cores the dirty upper register state left behind slows the
/// scalar and SSE code that runs next on the same thread (the assembly's Green function,
/// `exp` and `log` of libm) by a factor of about 3.5: measured on this project's 2-core
/// Xeon, the assembly of a 3000-panel hemisphere with symmetry took 0.70–0.75 s after an
/// LU instead of 0.16–0.24 s (the per-frequency times of `cargo bench --bench bem --
/// --breakdown`). `vzeroupper` on the threads of the pool (and the calling one) restores
/// the clean state.
pub(crate) struct ClearVectorState(pub(crate) Par);

impl Drop for ClearVectorState {
    fn drop(&mut self) {
        if let Par::Rayon(_) = self.0 {
            rayon::broadcast(|_| clear_upper_vector_state());
        }
        clear_upper_vector_state();
    }
}

/// `vzeroupper` on this thread, where the CPU has AVX; nothing elsewhere.
fn clear_upper_vector_state() {
    #[cfg(target_arch = "x86_64")]
    {
        #[target_feature(enable = "avx")]
        fn zero_upper() {
            std::arch::x86_64::_mm256_zeroupper();
        }
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU has AVX (checked just above)
            unsafe { zero_upper() }
        }
    }
}

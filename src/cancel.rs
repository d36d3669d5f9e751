//! A request to stop long work early, shared between threads: the caller keeps a clone
//! and sets it; the long kernels ([`crate::bem::solve::solve`] between frequencies,
//! [`crate::transfer::transfer`] between batches of faces, [`crate::timedomain::simulate`]
//! between steps) look at it and stop with their `Cancelled` error. The pipeline gets
//! its flag from its [`crate::pipeline::Reporter`], so that a caller (the Python
//! binding's Ctrl-C) stops a run within a stage, not only between stages.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// A shared stop flag; the default is one nobody can set (never cancelled).
#[derive(Debug, Clone, Default)]
pub struct CancelFlag(Option<Arc<AtomicBool>>);

impl CancelFlag {
    /// A flag that [`CancelFlag::cancel`] on any of its clones sets.
    pub fn new() -> CancelFlag {
        CancelFlag(Some(Arc::new(AtomicBool::new(false))))
    }

    /// Asks the work to stop.
    pub fn cancel(&self) {
        if let Some(f) = &self.0 {
            f.store(true, Ordering::Relaxed);
        }
    }

    /// Whether the work was asked to stop.
    pub fn is_cancelled(&self) -> bool {
        self.0.as_ref().is_some_and(|f| f.load(Ordering::Relaxed))
    }
}

/// Flags are not a parameter of the work's result: any two compare equal, so that the
/// options holding one keep their equality.
impl PartialEq for CancelFlag {
    fn eq(&self, _: &CancelFlag) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::CancelFlag;

    #[test]
    fn clones_share_the_flag_and_the_default_is_never_set() {
        let a = CancelFlag::new();
        let b = a.clone();
        assert!(!b.is_cancelled());
        a.cancel();
        assert!(b.is_cancelled());
        let never = CancelFlag::default();
        never.cancel();
        assert!(!never.is_cancelled());
    }
}

//! Stopping a long computation from outside it: the caller (the Python binding, on Ctrl-C)
//! raises a flag, and every long loop polls it every [`POLL_EVERY`] rows or steps and returns
//! [`Error::Interrupted`].
//!
//! The flag travels with the computation without changing any signature: [`run_with`] makes it
//! the current flag of the thread that runs the computation, and a loop that fans out to worker
//! threads reads [`Interrupt::current`] on the calling thread and hands it to its workers.

use std::cell::RefCell;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use crate::error::{Error, Result};

/// How many rows or steps a long loop runs between two looks at the flag: a relaxed atomic load,
/// so the look costs nothing next to a row, and rows take microseconds, so the loop stops within
/// milliseconds.
pub const POLL_EVERY: usize = 1024;

thread_local! {
    static CURRENT: RefCell<Option<Arc<AtomicBool>>> = const { RefCell::new(None) };
}

/// The stop flag of one computation; the default has none and never stops.
#[derive(Debug, Clone, Default)]
pub struct Interrupt(Option<Arc<AtomicBool>>);

impl Interrupt {
    /// The flag of the computation running on this thread.
    pub fn current() -> Self {
        Interrupt(CURRENT.with(|c| c.borrow().clone()))
    }

    /// Whether the caller asked to stop.
    pub fn raised(&self) -> bool {
        self.0.as_ref().is_some_and(|f| f.load(Ordering::Relaxed))
    }

    /// `Err(Error::Interrupted)` once the caller asked to stop.
    pub fn check(&self) -> Result<()> {
        if self.raised() {
            Err(Error::Interrupted)
        } else {
            Ok(())
        }
    }

    /// [`Interrupt::check`] at every [`POLL_EVERY`]-th count `i`.
    #[inline]
    pub fn poll(&self, i: usize) -> Result<()> {
        if i % POLL_EVERY == 0 {
            self.check()
        } else {
            Ok(())
        }
    }
}

/// Run `f` on this thread with `flag` as its stop flag.
pub fn run_with<T>(flag: Arc<AtomicBool>, f: impl FnOnce() -> T) -> T {
    let previous = CURRENT.with(|c| c.replace(Some(flag)));
    let result = f();
    CURRENT.with(|c| *c.borrow_mut() = previous);
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_flag_is_seen_only_inside_run_with() {
        assert!(!Interrupt::current().raised());
        let flag = Arc::new(AtomicBool::new(false));
        run_with(flag.clone(), || {
            let stop = Interrupt::current();
            assert!(stop.check().is_ok());
            flag.store(true, Ordering::Relaxed);
            assert_eq!(stop.check(), Err(Error::Interrupted));
            assert!(stop.poll(1).is_ok() && stop.poll(POLL_EVERY).is_err());
        });
        assert!(Interrupt::current().check().is_ok());
    }
}

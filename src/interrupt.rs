//! Cancellation of long computations. Every long loop of the core calls `Interrupt::tick` (every
//! `STRIDE` steps) or `check` and returns `CoreError::Interrupted` once the caller's poll asked to
//! stop. The poll is a plain closure (the binding layer's is Ctrl-C): it runs only on the thread
//! that made the `Interrupt`, at most every `PERIOD`; other threads see its answer as a flag, and
//! parallel work runs under `join`, whose calling thread keeps polling while the workers run.
use crate::error::{CoreError, Result};
use std::panic::{self, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering::Relaxed};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::thread::{self, ThreadId};
use std::time::{Duration, Instant};

/// Steps between two looks at the clock in `tick`.
pub const STRIDE: u64 = 1 << 10;
/// Least time between two polls: bounds both the delay of a stop and the cost of polling.
pub const PERIOD: Duration = Duration::from_millis(40);

/// A stop request that long computations poll. Once the poll has said "stop", every `check`
/// on any thread answers `Interrupted`.
pub struct Interrupt<'a> {
    poll: Option<&'a (dyn Fn() -> bool + Sync)>,
    owner: ThreadId,
    start: Instant,
    /// Nanoseconds after `start` from which the owner polls again.
    next_poll: AtomicU64,
    raised: AtomicBool,
    /// Calls of `stopped`.
    steps: AtomicU64,
}

impl<'a> Interrupt<'a> {
    /// An interrupt that `poll` (true = stop) can raise, polled on the calling thread.
    pub fn new(poll: &'a (dyn Fn() -> bool + Sync)) -> Self {
        Self {
            poll: Some(poll),
            ..Self::never()
        }
    }

    /// An interrupt that never stops anything (tests, callers without a way to cancel).
    pub fn never() -> Self {
        Self {
            poll: None,
            owner: thread::current().id(),
            start: Instant::now(),
            next_poll: AtomicU64::new(PERIOD.as_nanos() as u64),
            raised: AtomicBool::new(false),
            steps: AtomicU64::new(0),
        }
    }

    /// `Err(Interrupted)` once a stop was asked for; polls when due on the owner thread.
    pub fn check(&self) -> Result<()> {
        if !self.raised.load(Relaxed) && self.poll.is_some() && self.due() {
            self.poll_now();
        }
        if self.raised.load(Relaxed) {
            Err(CoreError::Interrupted)
        } else {
            Ok(())
        }
    }

    /// `check` on every `STRIDE`-th `step` of a hot loop, nothing on the others.
    #[inline]
    pub fn tick(&self, step: u64) -> Result<()> {
        if step.is_multiple_of(STRIDE) {
            self.check()
        } else {
            Ok(())
        }
    }

    /// `tick` as a bool for the closures of sequential loops (segment tests), counting its own
    /// calls as steps. A result computed after it said true must be discarded by a `check()?`.
    pub fn stopped(&self) -> bool {
        self.raised.load(Relaxed) || self.tick(self.steps.fetch_add(1, Relaxed) + 1).is_err()
    }

    /// Runs `work` (whose parallel workers cannot poll) on the rayon pool while this thread
    /// polls every `PERIOD`, so that the workers see a stop through `check`. Without a poll, or
    /// off the owner thread, `work` runs here.
    pub fn join<T: Send>(&self, work: impl FnOnce() -> T + Send) -> T {
        if self.poll.is_none()
            || thread::current().id() != self.owner
            || rayon::current_thread_index().is_some()
        {
            return work();
        }
        let (tx, rx) = mpsc::channel();
        rayon::in_place_scope(|s| {
            s.spawn(move |_| {
                let _ = tx.send(panic::catch_unwind(AssertUnwindSafe(work)));
            });
            loop {
                match rx.recv_timeout(PERIOD) {
                    Ok(done) => return done.unwrap_or_else(|p| panic::resume_unwind(p)),
                    Err(RecvTimeoutError::Timeout) => {
                        if !self.raised.load(Relaxed) {
                            self.poll_now();
                        }
                    }
                    Err(RecvTimeoutError::Disconnected) => {
                        unreachable!("the job sends its result before it ends")
                    }
                }
            }
        })
    }

    fn due(&self) -> bool {
        if thread::current().id() != self.owner {
            return false;
        }
        let now = self.start.elapsed().as_nanos() as u64;
        if now < self.next_poll.load(Relaxed) {
            return false;
        }
        self.next_poll
            .store(now + PERIOD.as_nanos() as u64, Relaxed);
        true
    }

    fn poll_now(&self) {
        if self.poll.is_some_and(|p| p()) {
            self.raised.store(true, Relaxed);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::AtomicUsize;

    #[test]
    fn a_stop_is_latched_and_seen_on_every_thread() {
        let asked = AtomicBool::new(false);
        let polls = AtomicUsize::new(0);
        let poll = || {
            polls.fetch_add(1, Relaxed);
            asked.load(Relaxed)
        };
        let stop = Interrupt::new(&poll);
        assert!(stop.check().is_ok() && stop.tick(1).is_ok());
        thread::sleep(PERIOD);
        asked.store(true, Relaxed);
        assert!(stop.tick(3).is_ok(), "only every STRIDE-th step checks");
        assert_eq!(stop.tick(STRIDE), Err(CoreError::Interrupted));
        asked.store(false, Relaxed);
        assert!(stop.stopped() && stop.check().is_err());
        thread::scope(|s| s.spawn(|| assert!(stop.check().is_err())).join().unwrap());
        assert!(Interrupt::never().check().is_ok());
    }

    #[test]
    fn join_polls_while_the_workers_run() {
        let asked = AtomicBool::new(false);
        let poll = || asked.load(Relaxed);
        let stop = Interrupt::new(&poll);
        let steps = stop.join(|| {
            asked.store(true, Relaxed);
            let mut n = 0u64;
            while stop.check().is_ok() {
                n += 1;
                thread::yield_now();
            }
            n
        });
        assert!(steps > 0 && stop.check().is_err());
        assert_eq!(Interrupt::never().join(|| 7), 7);
    }
}

//! A global allocator that counts allocations per thread, so a test can
//! check that a hot loop allocates nothing; and that can put a thread
//! under a [`Guard`], so the fuzzer catches a case that asks for too much
//! memory before it gets it.
//!
//! A guarded thread's allocations are checked against the guard's cap:
//! one allocation above it, or the thread's live total (bytes it allocated
//! less bytes it freed) rising above it, trips the guard. A global
//! allocator must not unwind, and returning null would abort the whole
//! test binary (`handle_alloc_error`), so a tripped thread instead records
//! why and where (a backtrace, taken with the guard lifted so that its own
//! allocations pass through), then sleeps for good inside the allocator:
//! the memory is never handed out, and the thread that runs the fuzzer
//! reads the record and moves on. A guard that is cancelled (its case ran
//! past its time budget) trips the same way at the thread's next
//! allocation, so that a runaway case stops burning a core and says where
//! it was.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicIsize, AtomicU8, AtomicUsize, Ordering};
use std::time::Duration;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
    static GUARD: Cell<Option<&'static Guard>> = const { Cell::new(None) };
}

fn bump() {
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

fn guard() -> Option<&'static Guard> {
    GUARD.try_with(Cell::get).ok().flatten()
}

/// Why a guard tripped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Trip {
    /// One allocation asked for more than the cap.
    Single,
    /// The thread's live total rose above the cap.
    Live,
    /// The guard was cancelled (the case ran out of time) and the thread
    /// allocated again.
    Cancelled,
}

/// The memory cap of one thread, and what tripped it.
#[derive(Debug)]
pub struct Guard {
    cap: usize,
    live: AtomicIsize,
    peak: AtomicUsize,
    cancelled: AtomicBool,
    /// 0: not tripped; else `Trip as u8 + 1`.
    trip: AtomicU8,
    /// The size of the allocation that tripped it, bytes.
    trip_size: AtomicUsize,
    /// The backtrace of the allocation that tripped it.
    backtrace: Mutex<Option<String>>,
}

impl Guard {
    /// A new guard with a cap in bytes (leaked: a tripped thread keeps
    /// using it for as long as the process lives).
    pub fn new(cap: usize) -> &'static Guard {
        Box::leak(Box::new(Guard {
            cap,
            live: AtomicIsize::new(0),
            peak: AtomicUsize::new(0),
            cancelled: AtomicBool::new(false),
            trip: AtomicU8::new(0),
            trip_size: AtomicUsize::new(0),
            backtrace: Mutex::new(None),
        }))
    }

    /// Puts the calling thread under this guard.
    pub fn enter(&'static self) {
        GUARD.with(|g| g.set(Some(self)));
    }

    /// Lifts the calling thread's guard (whichever it is), returning it.
    pub fn leave() -> Option<&'static Guard> {
        GUARD.try_with(Cell::take).ok().flatten()
    }

    /// Puts `g` back on the calling thread (after [`Guard::leave`]).
    pub fn restore(g: Option<&'static Guard>) {
        let _ = GUARD.try_with(|c| c.set(g));
    }

    /// Makes the guarded thread trip at its next allocation.
    pub fn cancel(&self) {
        self.cancelled.store(true, Ordering::SeqCst);
    }

    /// Why it tripped, the size asked for (bytes) and the backtrace, if it
    /// did.
    pub fn tripped(&self) -> Option<(Trip, usize, String)> {
        let kind = match self.trip.load(Ordering::SeqCst) {
            0 => return None,
            1 => Trip::Single,
            2 => Trip::Live,
            _ => Trip::Cancelled,
        };
        let bt = self
            .backtrace
            .lock()
            .map(|b| b.clone().unwrap_or_default())
            .unwrap_or_default();
        Some((kind, self.trip_size.load(Ordering::SeqCst), bt))
    }

    /// The highest live total seen, bytes.
    pub fn peak(&self) -> usize {
        self.peak.load(Ordering::Relaxed)
    }

    /// Checks an allocation of `size` bytes, of which `grow` are new to
    /// the live total; never returns if the guard trips.
    fn admit(&'static self, size: usize, grow: usize) {
        let kind = if self.cancelled.load(Ordering::Relaxed) {
            Some(Trip::Cancelled)
        } else if size > self.cap {
            Some(Trip::Single)
        } else {
            let live = self.live.fetch_add(grow as isize, Ordering::Relaxed) + grow as isize;
            let live = usize::try_from(live).unwrap_or(0);
            self.peak.fetch_max(live, Ordering::Relaxed);
            (live > self.cap).then_some(Trip::Live)
        };
        if let Some(kind) = kind {
            self.trip_now(kind, size);
        }
    }

    fn release(&self, size: usize) {
        self.live.fetch_sub(size as isize, Ordering::Relaxed);
    }

    /// Records the trip and sleeps for good. The guard is lifted first, so
    /// that the backtrace's own allocations pass straight through.
    fn trip_now(&'static self, kind: Trip, size: usize) -> ! {
        Guard::leave();
        self.trip_size.store(size, Ordering::SeqCst);
        let bt = std::backtrace::Backtrace::force_capture().to_string();
        if let Ok(mut b) = self.backtrace.lock() {
            *b = Some(bt);
        }
        self.trip.store(kind as u8 + 1, Ordering::SeqCst);
        loop {
            std::thread::sleep(Duration::from_secs(3600));
        }
    }
}

#[expect(unsafe_code, reason = "a counting wrapper around the system allocator")]
// SAFETY: every call forwards to `System` with the same arguments; a
// guarded thread that trips never returns from the call (it sleeps), so no
// pointer is handed out for it.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        bump();
        if let Some(g) = guard() {
            g.admit(layout.size(), layout.size());
        }
        // SAFETY: forwarded unchanged.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        if let Some(g) = guard() {
            g.release(layout.size());
        }
        // SAFETY: forwarded unchanged.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        bump();
        if let Some(g) = guard() {
            g.admit(layout.size(), layout.size());
        }
        // SAFETY: forwarded unchanged.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        bump();
        if let Some(g) = guard() {
            if new_size >= layout.size() {
                g.admit(new_size, new_size - layout.size());
            } else {
                g.release(layout.size() - new_size);
            }
        }
        // SAFETY: forwarded unchanged.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made so far on this thread.
pub fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

//! SIGINT, SIGTERM and SIGHUP ask the run to stop at the end of the current step, write a
//! checkpoint and exit cleanly. SIGHUP is caught because a closed terminal or a dropped remote
//! session sends it, and by default it kills the process without a checkpoint; a run started
//! under `nohup` (SIGHUP ignored) keeps ignoring it and runs on.
//!
//! Why plain `libc::signal`: neither `ctrlc` nor `signal-hook` is among the project's vendored
//! dependencies, while `libc` already is (through other crates). The handler only stores the
//! signal number in an atomic, which is async-signal-safe; the run polls it once per step, outside
//! the hot loops. The flag is process-wide by nature of signals.

use std::sync::atomic::{AtomicI32, Ordering};

static RECEIVED: AtomicI32 = AtomicI32::new(0);

extern "C" fn on_signal(sig: libc::c_int) {
    RECEIVED.store(sig, Ordering::Relaxed);
}

/// Installs the handlers (idempotent).
pub fn install() {
    let handler = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
    // SAFETY: `on_signal` is async-signal-safe (a single atomic store); `sigaction` with a null
    // new action only reads the current one into `old`, a zeroed plain C struct.
    unsafe {
        libc::signal(libc::SIGINT, handler);
        libc::signal(libc::SIGTERM, handler);
        let mut old: libc::sigaction = std::mem::zeroed();
        let read = libc::sigaction(libc::SIGHUP, std::ptr::null(), &mut old);
        if read != 0 || old.sa_sigaction != libc::SIG_IGN {
            libc::signal(libc::SIGHUP, handler);
        }
    }
}

/// The signal received since start, if any.
pub fn received() -> Option<i32> {
    match RECEIVED.load(Ordering::Relaxed) {
        0 => None,
        s => Some(s),
    }
}

/// Name of a signal number, for messages.
pub fn name(sig: i32) -> &'static str {
    match sig {
        libc::SIGINT => "SIGINT",
        libc::SIGTERM => "SIGTERM",
        libc::SIGHUP => "SIGHUP",
        _ => "signal",
    }
}

//! Interruption: SIGINT (Ctrl-C), SIGTERM and SIGHUP remove the unfinished
//! output of the run before the process exits.
//!
//! [`install`] starts one thread that waits for those signals (signal-hook's
//! iterator: the signal handler itself only wakes the thread, so the cleanup
//! runs as ordinary code). Output in progress is registered with
//! [`hexadob_report::folder::signals`]: on a signal the thread removes
//! everything registered ([`interrupt`](hexadob_report::folder::signals::interrupt),
//! which waits for a critical section that puts finished output in place),
//! says so on stderr and exits with 128 + the signal's number (130 for
//! SIGINT, 143 for SIGTERM, 129 for SIGHUP), as a shell reports a process
//! killed by it.
//!
//! Abort and out-of-memory kills cannot run any handler: the next command
//! that writes the same folder removes what they left. On platforms without
//! these signals (Windows), [`install`] does nothing and Ctrl-C ends the
//! process at once.

use std::sync::Once;

static INSTALL: Once = Once::new();

/// Starts the signal thread (once per process; later calls do nothing). If
/// the signals cannot be hooked, a warning is printed and the default
/// behaviour (immediate exit, leftovers removed by the next run) stays.
pub fn install() {
    INSTALL.call_once(|| {
        #[cfg(unix)]
        if let Err(e) = unix::start() {
            eprintln!(
                "warning: cannot handle interruption signals ({e}); an interrupted run \
                 leaves its temporary folder for the next run to remove"
            );
        }
    });
}

#[cfg(unix)]
mod unix {
    use signal_hook::consts::signal::{SIGHUP, SIGINT, SIGTERM};
    use signal_hook::iterator::Signals;

    fn name(signal: i32) -> &'static str {
        match signal {
            SIGINT => "SIGINT",
            SIGTERM => "SIGTERM",
            SIGHUP => "SIGHUP",
            _ => "a signal",
        }
    }

    pub(super) fn start() -> std::io::Result<()> {
        let mut signals = Signals::new([SIGINT, SIGTERM, SIGHUP])?;
        std::thread::Builder::new()
            .name("signals".into())
            .spawn(move || {
                if let Some(signal) = signals.forever().next() {
                    let interrupted = hexadob_report::folder::signals::interrupt();
                    let removed = &interrupted.removed;
                    let what = if removed.is_empty() {
                        String::new()
                    } else {
                        let list: Vec<String> =
                            removed.iter().map(|p| p.display().to_string()).collect();
                        format!("; removed the unfinished output {}", list.join(", "))
                    };
                    eprintln!("\ninterrupted by {}{what}", name(signal));
                    std::process::exit(128 + signal);
                }
            })?;
        Ok(())
    }
}

//! The signal handling of `flexbeam run`, for the studies: SIGINT and
//! SIGTERM ask the study to stop at the next step boundary of the run in
//! progress (its files are then written as for any other end); a second
//! signal ends the process at once, which still leaves whole CSV rows.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, OnceLock};

/// The handlers of this process, once installed.
static INSTALLED: OnceLock<Interrupts> = OnceLock::new();

/// Installs the handlers for the whole process (once).
///
/// # Errors
/// If a handler cannot be registered.
pub fn install() -> Result<(), String> {
    if INSTALLED.get().is_none() {
        let _ = INSTALLED.set(Interrupts::install()?);
    }
    Ok(())
}

/// Whether a signal came (false before [`install`]).
pub fn interrupted() -> bool {
    INSTALLED.get().is_some_and(Interrupts::came)
}

/// The exit status the first signal asks for, if one came.
pub fn status() -> Option<u8> {
    INSTALLED.get().and_then(Interrupts::status)
}

/// The exit status of a study stopped by SIGINT: 128 + 2.
pub const EXIT_SIGINT: u8 = 130;
/// The exit status of a study stopped by SIGTERM: 128 + 15.
pub const EXIT_SIGTERM: u8 = 143;

/// Whether a signal came, and which exit status it asks for.
#[derive(Clone)]
pub struct Interrupts(Arc<AtomicUsize>);

impl Interrupts {
    /// Installs the handlers.
    ///
    /// # Errors
    /// If a handler cannot be registered.
    pub fn install() -> Result<Self, String> {
        use signal_hook::consts::{SIGINT, SIGTERM};
        let stop = Arc::new(AtomicBool::new(false));
        let code = Arc::new(AtomicUsize::new(0));
        for (signal, status) in [(SIGINT, EXIT_SIGINT), (SIGTERM, EXIT_SIGTERM)] {
            let fail = |e: std::io::Error| format!("cannot install the signal handlers: {e}");
            // Registered first, so it runs before the flag is set: it exits
            // only on a signal after the first.
            signal_hook::flag::register_conditional_shutdown(signal, status.into(), stop.clone())
                .map_err(fail)?;
            signal_hook::flag::register(signal, stop.clone()).map_err(fail)?;
            signal_hook::flag::register_usize(signal, code.clone(), status.into()).map_err(fail)?;
        }
        Ok(Interrupts(code))
    }

    /// Whether a signal came.
    pub fn came(&self) -> bool {
        self.0.load(Ordering::Relaxed) != 0
    }

    /// The exit status the first signal asks for, if one came.
    pub fn status(&self) -> Option<u8> {
        let code = self.0.load(Ordering::Relaxed);
        (code != 0).then(|| u8::try_from(code).unwrap_or(EXIT_SIGINT))
    }
}

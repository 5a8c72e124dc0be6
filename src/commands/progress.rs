//! Progress bars on standard error. They are drawn only when standard error
//! is a terminal, so piped or captured output (scripts, tests, CSV on
//! standard output) is the same with and without them.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::Duration;

/// Whether progress is drawn: standard error is a terminal.
pub fn shown() -> bool {
    std::io::stderr().is_terminal()
}

/// A bar of `len` steps counted in `unit` (e.g. "missions"), with the elapsed
/// time and an ETA; it ticks on its own, so a long step still shows time
/// passing. Hidden unless [`shown`].
pub fn bar(len: u64, unit: &str) -> ProgressBar {
    if !shown() {
        return ProgressBar::hidden();
    }
    let b = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
    b.set_style(
        ProgressStyle::with_template(&format!(
            "{{spinner}} [{{elapsed_precise}}] {{wide_bar}} {{pos}}/{{len}} {unit}, ETA {{eta}} {{msg}}"
        ))
        .expect("the template is valid"),
    );
    b.enable_steady_tick(Duration::from_millis(200));
    b
}

/// Prints a line on standard error, above the bar when one is drawn.
pub fn line(bar: &ProgressBar, text: impl AsRef<str>) {
    if bar.is_hidden() {
        eprintln!("{}", text.as_ref());
    } else {
        bar.println(text.as_ref());
    }
}

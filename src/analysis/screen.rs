//! What an engine run printed: its screen, kept beside the run and read for an error.

use std::path::Path;
use std::process::Output;

/// The screen of a finished run: stdout followed by stderr.
pub struct Screen {
    /// The text, stdout then stderr.
    pub text: String,
    /// The run failed: a nonzero exit or a line starting with `ERROR`.
    pub failed: bool,
}

impl Screen {
    /// The screen of `out`, also written to `save` (best effort: a run is not refused because
    /// its screen could not be kept).
    pub fn of(out: &Output, save: &Path) -> Screen {
        let text = format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        let _ = std::fs::write(save, &text);
        let failed = !out.status.success() || text.lines().any(|l| l.starts_with("ERROR"));
        Screen { text, failed }
    }

    /// The first line that `is_error` accepts, if any.
    pub fn first_error(&self, is_error: impl Fn(&str) -> bool) -> Option<&str> {
        self.text.lines().find(|l| is_error(l))
    }
}

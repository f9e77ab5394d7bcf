//! Progress bars drawn from the library's progress callback: one bar per stage
//! (a new label or total starts the next), on stderr (indicatif hides it when
//! stderr is not a terminal).

use gentlegrip_experiments::Progress;
use indicatif::{ProgressBar, ProgressStyle};
use std::sync::Mutex;

/// The bar of the stage being reported.
struct Stage {
    label: String,
    total: u64,
    bar: ProgressBar,
}

/// Progress bars for one run.
pub struct Bars {
    show: bool,
    stage: Mutex<Option<Stage>>,
}

impl Bars {
    /// Bars that draw when `show` (none otherwise).
    pub fn new(show: bool) -> Self {
        Bars {
            show,
            stage: Mutex::new(None),
        }
    }

    /// Show `p`: on the current stage's bar, or on a new bar for a new stage.
    pub fn update(&self, p: Progress<'_>) {
        if !self.show {
            return;
        }
        let mut stage = self.stage.lock().unwrap_or_else(|e| e.into_inner());
        let same = stage
            .as_ref()
            .is_some_and(|s| s.label == p.label && s.total == p.total);
        if !same {
            if let Some(old) = stage.take() {
                old.bar.finish_and_clear();
            }
            *stage = Some(Stage {
                label: p.label.to_string(),
                total: p.total,
                bar: bar(p.total),
            });
        }
        if let Some(s) = stage.as_ref() {
            s.bar.set_position(p.done);
            s.bar.set_message(if p.detail.is_empty() {
                p.label.to_string()
            } else {
                p.detail.to_string()
            });
        }
    }

    /// Clear the last bar.
    pub fn finish(&self) {
        let mut stage = self.stage.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(old) = stage.take() {
            old.bar.finish_and_clear();
        }
    }
}

fn bar(total: u64) -> ProgressBar {
    let b = ProgressBar::new(total);
    b.set_style(
        ProgressStyle::with_template(
            "{spinner} {msg:>16} {bar:40} {pos}/{len} {elapsed_precise} (eta {eta})",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    b
}

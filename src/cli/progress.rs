//! The progress bar of `ibvessel run`.

use indicatif::{ProgressBar, ProgressStyle};

use crate::simulation::Progress;

/// Simulated time, steps per second and time left on stderr; nothing when quiet. indicatif
/// hides the bar by itself when stderr is not a terminal, so logs stay clean.
pub struct Bar {
    quiet: bool,
    t_end: f64,
    bar: Option<ProgressBar>,
}

impl Bar {
    pub fn new(quiet: bool) -> Self {
        Bar {
            quiet,
            t_end: 0.0,
            bar: None,
        }
    }
}

impl Progress for Bar {
    fn start(&mut self, t_end: f64, steps: usize) {
        self.t_end = t_end;
        if self.quiet {
            return;
        }
        let bar = ProgressBar::new(steps as u64);
        let style = ProgressStyle::with_template(
            "[{bar:30}] t = {msg} s  step {pos}/{len}  {per_sec}  ETA {eta}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> ");
        bar.set_style(style);
        self.bar = Some(bar);
    }

    fn update(&mut self, t: f64, step: usize) {
        if let Some(bar) = &self.bar {
            // The message is formatted about a thousand times per run, not every step.
            let every = (bar.length().unwrap_or(1) / 1000).max(1);
            if (step as u64).is_multiple_of(every) {
                bar.set_position(step as u64);
                bar.set_message(format!("{t:.4}/{}", self.t_end));
            }
        }
    }

    fn warn(&mut self, message: &str) {
        match &self.bar {
            Some(bar) => bar.println(message),
            None => crate::say_stderr!("{message}"),
        }
    }

    fn finish(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
    }
}

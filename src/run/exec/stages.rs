//! The stages of a deck: its runs grouped by the last `label` the script passed or jumped to,
//! with their simulated and wall times, for the run summary. A LIGGGHTS deck marks its stages
//! with labels anyway where it loops (`label press` ... `jump SELF press`); a label that no
//! jump uses is a no-op in both engines, so decks may add them freely.

use std::time::Duration;

use crate::run::StageTime;

use super::Executor;

/// The stage name of runs before the deck's first label.
pub(super) const BEFORE_LABELS: &str = "start";

impl Executor<'_> {
    /// File a finished run of `steps` steps that started at simulated time `time0` and took
    /// `wall`.
    pub(super) fn record_stage(&mut self, steps: u64, time0: f64, wall: Duration) {
        let label = self
            .interp
            .last_label()
            .unwrap_or(BEFORE_LABELS)
            .to_string();
        let time1 = self.st.sim.as_ref().map_or(time0, |s| s.time());
        match self.st.stages.last_mut() {
            Some(last) if last.label == label => {
                last.runs += 1;
                last.steps += steps;
                last.time_end = time1;
                last.wall += wall;
            }
            _ => self.st.stages.push(StageTime {
                label,
                runs: 1,
                steps,
                time_start: time0,
                time_end: time1,
                wall,
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::run::tests::{BOX, HERTZ};
    use crate::run::{run_deck_text, Progress, RunOptions};

    fn deck() -> String {
        format!(
            "{BOX}create_atoms 1 single 0 0 0
set atom 1 diameter 2e-4 density 1541.1
{HERTZ}timestep 1e-6
fix integr all nve/sphere
run 5
label press
variable k loop 3
label again
run 10
next k
jump SELF again
label hold
run 7
"
        )
    }

    fn run(deck: &str) -> (crate::run::RunSummary, String) {
        let opts = RunOptions {
            progress: Progress::Off,
            threads: 1,
            ..RunOptions::default()
        };
        let mut screen = Vec::new();
        let s = run_deck_text("stages.in", deck, &[], &opts, &mut screen).unwrap();
        (s, String::from_utf8(screen).unwrap())
    }

    #[test]
    fn runs_are_grouped_by_the_last_label() {
        let (s, screen) = run(&deck());
        let got: Vec<(&str, usize, u64)> = s
            .stages
            .iter()
            .map(|t| (t.label.as_str(), t.runs, t.steps))
            .collect();
        // The loop's label `again` is passed once and jumped to twice: one stage.
        assert_eq!(got, [("start", 1, 5), ("again", 3, 30), ("hold", 1, 7)]);
        assert!((s.stages[1].time_start - 5e-6).abs() < 1e-15);
        assert!((s.stages[1].time_end - 35e-6).abs() < 1e-15);
        assert!(
            screen.contains("mcdem run: stage again: 3 runs, 30 steps, simulated 5e-06 -> 3.5e-05 s (3e-05 s), wall "),
            "{screen}"
        );
    }

    #[test]
    fn decks_without_labels_list_no_stages() {
        let deck = deck();
        let deck = deck.split("label press").next().unwrap();
        let (s, screen) = run(deck);
        assert!(s.stages.is_empty());
        assert!(!screen.contains("mcdem run: stage"), "{screen}");
    }
}

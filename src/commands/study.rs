//! `h2hev study`.

use super::front::parse_archs;
use super::progress;
use super::{load_params, read_options, settings_from};
use crate::cli::StudyArgs;
use anyhow::Result;
use h2hev::study::{collect_inputs, run_study, Progress, StudyConfig, StudyDir};
use h2hev::vehicle::Convention;
use indicatif::ProgressBar;
use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Progress: a bar with ETA on a terminal, one line per mission otherwise.
struct Reporter {
    bar: Option<ProgressBar>,
    total: AtomicUsize,
    done: AtomicUsize,
}

impl Reporter {
    fn new() -> Self {
        Self {
            bar: progress::shown().then(|| progress::bar(0, "missions")),
            total: AtomicUsize::new(0),
            done: AtomicUsize::new(0),
        }
    }

    fn event(&self, p: Progress) {
        match p {
            Progress::Planned { to_run, skipped } => {
                self.total.store(to_run, Ordering::SeqCst);
                let line = format!("study: {to_run} missions to evaluate, {skipped} done before");
                match &self.bar {
                    Some(b) => {
                        b.set_length(to_run as u64);
                        b.println(line);
                    }
                    None => eprintln!("{line}"),
                }
            }
            Progress::Finished {
                id,
                error,
                wall_s,
                warnings,
            } => {
                for w in warnings {
                    self.line(format!("warning: {id}: {w}"));
                }
                let n = self.done.fetch_add(1, Ordering::SeqCst) + 1;
                let total = self.total.load(Ordering::SeqCst);
                match (&self.bar, error) {
                    (Some(b), None) => {
                        b.set_message(id.to_string());
                        b.inc(1);
                    }
                    (Some(b), Some(e)) => {
                        b.println(format!("failed: {id}: {e}"));
                        b.inc(1);
                    }
                    (None, None) => eprintln!("study: [{n}/{total}] {id} ok ({wall_s:.1} s)"),
                    (None, Some(e)) => eprintln!("study: [{n}/{total}] {id} FAILED: {e}"),
                }
            }
        }
    }

    /// One line above the bar, or on standard error without one.
    fn line(&self, line: String) {
        match &self.bar {
            Some(b) => b.println(line),
            None => eprintln!("{line}"),
        }
    }

    fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

pub fn run(a: StudyArgs) -> Result<ExitCode> {
    let archs = parse_archs(&a.arch)?;
    let params = load_params(&a.model, Convention::Fair)?;
    let settings = settings_from(&a.model, &a.grid)?;
    let inputs = collect_inputs(&a.inputs)?;
    for s in &inputs.skipped {
        eprintln!("study: skipped {}: {}", s.path.display(), s.reason);
    }
    let inputs = inputs.missions;
    let cfg = StudyConfig {
        out_dir: a.out.clone(),
        archs,
        params,
        vehicle_file: a.model.vehicle.clone(),
        settings,
        resume: a.resume,
        shard: a.shard,
        threads: a.threads,
        read: read_options(&a.input),
    };
    let reporter = Reporter::new();
    let summary = run_study(&cfg, &inputs, &|p| reporter.event(p));
    reporter.finish();
    let summary = summary?;
    let dir = StudyDir(a.out.clone());
    eprintln!(
        "study: shard {} has {} missions: {} evaluated now, {} from before, {} failed; {} rows in {}",
        a.shard,
        summary.selected,
        summary.evaluated,
        summary.skipped,
        summary.failures.len(),
        summary.rows,
        dir.missions().display()
    );
    if summary.failures.is_empty() {
        Ok(ExitCode::SUCCESS)
    } else {
        eprintln!(
            "study: {} missions failed; see {}",
            summary.failures.len(),
            dir.failures().display()
        );
        Ok(ExitCode::from(1))
    }
}

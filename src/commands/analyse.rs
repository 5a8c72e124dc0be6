//! `h2hev analyse`.

use crate::cli::AnalyseArgs;
use anyhow::{bail, Result};
use h2hev::analyse::bootstrap::BootstrapSettings;
use h2hev::analyse::report::summary_text;
use h2hev::analyse::studies::StudySource;
use h2hev::analyse::{analyse, AnalyseConfig};
use std::path::Path;
use std::process::ExitCode;

/// Whether two paths name the same folder.
fn same_dir(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    }
}

/// The studies of the positional folders and the `--label NAME=DIR` options.
fn sources(a: &AnalyseArgs) -> Result<Vec<StudySource>> {
    let mut out: Vec<StudySource> = a
        .studies
        .iter()
        .map(|d| StudySource {
            dir: d.clone(),
            label: None,
        })
        .collect();
    for (name, dir) in &a.label {
        match out.iter_mut().find(|s| same_dir(&s.dir, dir)) {
            Some(s) if s.label.is_some() => {
                bail!(
                    "--label {name}={}: that study is labelled twice",
                    dir.display()
                )
            }
            Some(s) => s.label = Some(name.to_string()),
            None => out.push(StudySource {
                dir: dir.clone(),
                label: Some(name.to_string()),
            }),
        }
    }
    Ok(out)
}

fn config(a: &AnalyseArgs) -> Result<AnalyseConfig> {
    let cfg = AnalyseConfig {
        studies: sources(a)?,
        cycle_dirs: a.cycles.clone(),
        out: a.out.clone(),
        bootstrap: BootstrapSettings {
            resamples: a.resamples,
            seed: a.seed,
            confidence: 0.95,
        },
        half_width: a.half_width / 100.0,
        fronts: !a.no_fronts,
    };
    cfg.validate()?;
    Ok(cfg)
}

pub fn run(a: AnalyseArgs) -> Result<ExitCode> {
    let cfg = config(&a)?;
    let analysis = analyse(&cfg)?;
    print!("{}", summary_text(&analysis));
    println!("\nwritten to {}", cfg.out.display());
    Ok(ExitCode::SUCCESS)
}

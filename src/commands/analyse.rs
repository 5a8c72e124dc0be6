//! `h2hev analyse`.

use crate::cli::AnalyseArgs;
use anyhow::{bail, Result};
use h2hev::analyse::bootstrap::BootstrapSettings;
use h2hev::analyse::report::summary_text;
use h2hev::analyse::studies::StudySource;
use h2hev::analyse::{analyse, AnalyseConfig};
use std::path::{Path, PathBuf};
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
    for l in &a.label {
        let Some((name, dir)) = l.split_once('=') else {
            bail!("--label `{l}`: expected NAME=DIR, e.g. --label monaco=results/monaco-200/study");
        };
        let (name, dir) = (name.trim(), PathBuf::from(dir.trim()));
        if name.is_empty() || dir.as_os_str().is_empty() {
            bail!("--label `{l}`: expected NAME=DIR with a non-empty name and folder");
        }
        match out.iter_mut().find(|s| same_dir(&s.dir, &dir)) {
            Some(s) if s.label.is_some() => {
                bail!("--label `{l}`: {} is labelled twice", dir.display())
            }
            Some(s) => s.label = Some(name.to_string()),
            None => out.push(StudySource {
                dir,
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

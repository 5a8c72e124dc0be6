//! What the integration tests share: the binary and a coarse grid.

use assert_cmd::Command;
use h2hev::cycle::Cycle;
use std::path::{Path, PathBuf};

/// The `h2hev` binary of this build.
#[allow(dead_code)] // not every test crate uses it
pub fn h2hev() -> Command {
    Command::cargo_bin("h2hev").expect("the binary is built")
}

/// The repository root (the crate's folder).
#[allow(dead_code)] // not every test crate uses it
pub fn repo() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The binary, run in the repository root (for commands that name its files).
#[allow(dead_code)] // not every test crate uses it
pub fn h2hev_in_repo() -> Command {
    let mut cmd = h2hev();
    cmd.current_dir(repo());
    cmd
}

/// A fresh (removed) folder `<test tmp>/<group>/<name>`.
#[allow(dead_code)] // not every test crate uses it
pub fn fresh_dir(group: &str, name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(group)
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// A coarse DP and control grid: fast; the numbers are not the point.
#[allow(dead_code)] // not every test crate uses it
pub const COARSE_GRID: [&str; 8] = [
    "--soc-step",
    "0.005",
    "--torque-steps",
    "8",
    "--speed-steps",
    "5",
    "--split-steps",
    "3",
];

/// Few fill points per front, for studies over many missions.
#[allow(dead_code)] // not every test crate uses it
pub const FEW_POINTS: [&str; 2] = ["--points", "5"];

/// A trapezoid-speed mission: for each peak, accelerate, hold, brake, stand.
#[allow(dead_code)] // not every test crate uses it
pub fn write_cycle(dir: &Path, name: &str, peaks: &[f64], hold: usize, slope: f64, network: &str) {
    let (mut t, mut v, mut z) = (0.0, 0.0f64, 100.0);
    let (mut ts, mut vs, mut zs) = (vec![0.0], vec![0.0], vec![z]);
    let mut push = |t: f64, v: f64, z: f64| {
        ts.push(t);
        vs.push(v);
        zs.push(z);
    };
    for &peak in peaks {
        while v < peak {
            v = (v + 1.2).min(peak);
            t += 1.0;
            z += slope * v;
            push(t, v, z);
        }
        for _ in 0..hold {
            t += 1.0;
            z += slope * v;
            push(t, v, z);
        }
        while v > 0.0 {
            v = (v - 1.5).max(0.0);
            t += 1.0;
            z += slope * v;
            push(t, v, z);
        }
        for _ in 0..4 {
            t += 1.0;
            push(t, 0.0, z);
        }
    }
    let mut c = Cycle::new(name, ts, vs, Some(zs), None).unwrap();
    if !network.is_empty() {
        c = c
            .with_metadata("network", network)
            .with_metadata("seed", "7");
    }
    c.write_csv(&dir.join(format!("{name}.csv"))).unwrap();
}

/// `n` missions of 60–200 s in `dir`, in two networks.
#[allow(dead_code)] // not every test crate uses it
pub fn mission_set(dir: &Path, n: usize) {
    std::fs::create_dir_all(dir).unwrap();
    for i in 0..n {
        let k = i as f64;
        let peaks: Vec<f64> = (0..1 + i % 3)
            .map(|j| 7.0 + ((k * 3.7 + j as f64 * 5.3) % 15.0))
            .collect();
        let (net, slope) = if i % 2 == 0 {
            ("flat", 0.0)
        } else {
            ("hilly", 0.02)
        };
        write_cycle(
            dir,
            &format!("m{i:02}"),
            &peaks,
            10 + (i * 7) % 25,
            slope,
            net,
        );
    }
}

#[allow(dead_code)] // not every test crate uses it
pub fn study(inputs: &[&Path], out: &Path, extra: &[&str]) -> assert_cmd::assert::Assert {
    let mut c = h2hev();
    c.arg("study")
        .args(inputs)
        .arg("--out")
        .arg(out)
        .args(COARSE_GRID)
        .args(FEW_POINTS)
        .args(extra);
    c.assert()
}

#[allow(dead_code)] // not every test crate uses it
pub fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Runs the binary with `args` in `dir` under util-linux `script`, so that its
/// standard streams are a terminal; returns what the terminal showed.
#[allow(dead_code)] // not every test crate uses it
pub fn on_a_terminal(dir: &Path, args: &[&str]) -> String {
    let line = std::iter::once(env!("CARGO_BIN_EXE_h2hev"))
        .chain(args.iter().copied())
        .map(|a| format!("'{a}'"))
        .collect::<Vec<_>>()
        .join(" ");
    let out = std::process::Command::new("script")
        .args(["-qec", &line, "/dev/null"])
        .current_dir(dir)
        .output()
        .expect("this test needs `script` (util-linux) to make a pseudo-terminal");
    assert!(out.status.success(), "{line}: {}", out.status);
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Checks that `<stem>.svg` and `<stem>.png` are one figure at print size
/// (`width_px` wide at 300 dpi: the SVG's width in inches and the PNG's
/// pixels and pHYs resolution); returns the SVG.
#[allow(dead_code)] // not every test crate uses it
pub fn print_figure(stem: &Path, width_px: u32) -> String {
    let svg_path = stem.with_extension("svg");
    let svg = std::fs::read_to_string(&svg_path)
        .unwrap_or_else(|e| panic!("{}: {e}", svg_path.display()));
    let inches = format!("<svg width=\"{:.3}in\"", f64::from(width_px) / 300.0);
    assert!(
        svg.starts_with(&inches),
        "{}: {}",
        svg_path.display(),
        &svg[..60.min(svg.len())]
    );
    assert!(svg.trim_end().ends_with("</svg>"), "{}", svg_path.display());
    let png_path = stem.with_extension("png");
    let file =
        std::fs::File::open(&png_path).unwrap_or_else(|e| panic!("{}: {e}", png_path.display()));
    let reader = png::Decoder::new(file).read_info().unwrap();
    let info = reader.info();
    assert_eq!(info.width, width_px, "{}", png_path.display());
    let (_, h) = svg_view_box(&svg);
    assert_eq!(
        info.height,
        h,
        "{}: PNG and SVG of one size",
        png_path.display()
    );
    let dims = info.pixel_dims.expect("pHYs");
    assert_eq!((dims.xppu, dims.yppu), (11811, 11811), "300 dpi");
    svg
}

/// Width and height of an SVG's view box.
#[allow(dead_code)] // not every test crate uses it
pub fn svg_view_box(svg: &str) -> (u32, u32) {
    let vb = svg.split("viewBox=\"0 0 ").nth(1).expect("a view box");
    let mut it = vb.split(['"', ' ']).map(|x| x.parse::<u32>().unwrap());
    (it.next().unwrap(), it.next().unwrap())
}

/// How often `label` is drawn as a whole text element of an SVG.
#[allow(dead_code)] // not every test crate uses it
pub fn svg_text_count(svg: &str, label: &str) -> usize {
    svg.matches(&format!(">\n{label}\n</text>")).count()
}

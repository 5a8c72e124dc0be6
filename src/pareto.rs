//! The H2–NOx Pareto front of one architecture on one mission: a sweep of
//! the NOx weight λ_N whose range is found automatically, and the special
//! calibrations S★ (λ_N = 0), S■ (least NOx), S▲ (NOx = 0.1·NOx₀, by root
//! finding on λ_N) and S⁻⁻ (NOx = NOx₀, read off the front after a search on
//! λ_N has put a point near NOx₀) of MODEL.md §8; both searches step as
//! [`bracket`] says.

use crate::components::Battery;
use crate::ocp::{solve_weight, solve_weights, DpSettings, OcpError, OperatingPoint};
use crate::parallel::try_map;
use crate::vehicle::candidates::CandidateSet;
use serde::{Deserialize, Serialize};

mod bracket;

use bracket::Bracketing;

/// The first rung of the λ_N ladder is λ_ref / this (λ_ref = H2★/NOx★, g H2 per g NOx).
pub const LADDER_START_DIVISOR: f64 = 64.0;
/// Rungs of the first λ_N ladder.
pub const LADDER_RUNGS: i32 = 8;
/// Ratio of neighbouring rungs of the λ_N ladder (and of its extension).
pub const LADDER_STEP: f64 = 4.0;
/// The ladder is not extended beyond this λ_N, g H2 per g NOx.
pub const LADDER_CAP: f64 = 1e12;
/// NOx★ below this, g, is taken as this in λ_ref = H2★/NOx★.
pub const NOX_FLOOR_G: f64 = 1e-12;
/// Two weights closer than this ratio bracket a NOx jump that no weight
/// between them resolves (the front has a gap there).
pub const WEIGHT_RATIO_RESOLVED: f64 = 1.001;

/// λ_ref = H2/NOx, g H2 per g NOx: the weight at which NOx is priced like H2
/// at that operating point (NOx floored at [`NOX_FLOOR_G`]).
pub fn reference_weight(h2_g: f64, nox_g: f64) -> f64 {
    h2_g / nox_g.max(NOX_FLOOR_G)
}

/// The first λ_N ladder of a front: λ_ref/64 · 4^j, j = 0 … 7.
pub fn first_ladder(lambda_ref: f64) -> Vec<f64> {
    let lo = lambda_ref / LADDER_START_DIVISOR;
    (0..LADDER_RUNGS)
        .map(|j| lo * LADDER_STEP.powi(j))
        .collect()
}

/// Settings of the weight sweep.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SweepSettings {
    /// Least number of points on a front.
    pub min_points: usize,
    /// NOx has stopped falling when one ×4 step of λ_N lowers it by less than this share.
    pub nox_flat_tolerance: f64,
    /// S▲ is accepted when its NOx is within this share of the target.
    pub target_tolerance: f64,
    /// Root-finding iterations for S▲ before falling back to interpolation.
    pub max_root_iterations: usize,
    /// S▲ target as a share of NOx₀ (0.1: 90 % less than base).
    pub s_tri_nox_share: f64,
    /// S⁻⁻: points are added near NOx₀ until one lies within this share of it.
    pub equal_nox_tolerance: f64,
    /// S⁻⁻: most weights solved for that.
    pub equal_nox_max_refinements: usize,
}

impl Default for SweepSettings {
    fn default() -> Self {
        Self {
            min_points: 20,
            nox_flat_tolerance: 0.005,
            target_tolerance: 0.01,
            max_root_iterations: 12,
            s_tri_nox_share: 0.1,
            equal_nox_tolerance: 0.05,
            equal_nox_max_refinements: 8,
        }
    }
}

/// A computed front.
#[derive(Clone, Debug, Serialize)]
pub struct Front {
    /// All solved points, by increasing weight.
    pub points: Vec<OperatingPoint>,
    /// S★: the H2-optimal point (λ_N = 0).
    pub star: usize,
    /// S■: the point with the least NOx.
    pub square: usize,
    /// S▲: the point found by root finding (None when unreachable or interpolated).
    pub triangle: Option<usize>,
    /// H2 at S▲, g (interpolated on the front where no weight hits the target).
    pub triangle_h2_g: f64,
    /// NOx at S▲, g.
    pub triangle_nox_g: f64,
    /// Whether NOx = 0.1·NOx₀ is reachable.
    pub triangle_reachable: bool,
}

impl Front {
    /// Adds a solved point, keeping the points by weight and S★, S■ and S▲
    /// on the same points (S★, λ_N = 0, stays first).
    fn insert(&mut self, p: OperatingPoint) {
        let tri_weight = self.triangle.map(|i| self.points[i].weight);
        self.points.push(p);
        sort_by_weight(&mut self.points);
        self.square = argmin_nox(&self.points);
        self.triangle = tri_weight.and_then(|w| self.points.iter().position(|q| q.weight == w));
    }
}

/// Mission-level context for a sweep.
pub struct SweepInput<'a> {
    /// Candidates of the architecture.
    pub set: &'a CandidateSet,
    /// Battery.
    pub battery: &'a Battery,
    /// Stage length, s.
    pub dt: f64,
    /// DP settings.
    pub dp: &'a DpSettings,
    /// Base-vehicle NOx NOx₀, g.
    pub nox_0_g: f64,
}

impl SweepInput<'_> {
    /// Solves one weight.
    fn solve(&self, w: f64) -> Result<OperatingPoint, OcpError> {
        solve_weight(self.set, self.battery, self.dt, self.dp, w)
    }

    /// Solves `weights` as one family per thread (contiguous chunks, so that
    /// neighbouring weights, whose staircases overlap most, share a pass);
    /// an error is that of the first failing chunk ([`try_map`]).
    fn solve_all(&self, weights: &[f64]) -> Result<Vec<OperatingPoint>, OcpError> {
        let chunk = weights.len().div_ceil(rayon::current_num_threads()).max(1);
        let chunks: Vec<&[f64]> = weights.chunks(chunk).collect();
        let solved = try_map(&chunks, |w| {
            solve_weights(self.set, self.battery, self.dt, self.dp, w)
        })?;
        Ok(solved.into_iter().flatten().collect())
    }
}

/// One weighted solve, as the S▲ and S⁻⁻ searches call it.
type Solve<'a> = dyn Fn(f64) -> Result<OperatingPoint, OcpError> + Sync + 'a;

/// Computes the front: λ_N = 0, a ×4 ladder ([`first_ladder`]) from λ_ref = H2★/NOx★ until
/// NOx stops falling, log-spaced fill points up to `min_points` together with
/// the first step of each search, then S▲ and the points near NOx₀ for S⁻⁻
/// ([`refine_at_nox`]). The two searches are sequential (S⁻⁻ sees the points
/// S▲ added); [`solve_ahead`] runs them side by side first, and the
/// sequential pass takes a point solved ahead wherever it asks for exactly
/// that weight, so the front is the same bits.
pub fn compute_front(input: &SweepInput, s: &SweepSettings) -> Result<Front, OcpError> {
    let mut front = sweep(input, s)?;
    let target = s.s_tri_nox_share * input.nox_0_g;
    let ahead = solve_ahead(input, s, &front, target);
    let solve = |w: f64| match ahead.iter().find(|p| p.weight.to_bits() == w.to_bits()) {
        Some(p) => Ok(p.clone()),
        None => input.solve(w),
    };
    searches(&solve, s, &mut front, input.nox_0_g, target, Search::Both)?;
    Ok(front)
}

/// The sweep of a front before its S▲ and S⁻⁻ searches: λ_N = 0, the
/// ladder until NOx stops falling, and the fill points with the searches'
/// first steps ([`first_search_steps`]) in one parallel solve; S■ and
/// whether S▲ is reachable.
fn sweep(input: &SweepInput, s: &SweepSettings) -> Result<Front, OcpError> {
    let star = input.solve(0.0)?;
    let lambda_ref = reference_weight(star.h2_g, star.nox_g);
    let mut points = vec![star];
    let mut hi = lambda_ref;
    let ladder = first_ladder(lambda_ref);
    let mut lo = ladder[0];
    points.extend(input.solve_all(&ladder)?);
    while !nox_flat(&points, s.nox_flat_tolerance) && hi < LADDER_CAP {
        hi = points.last().map(|p| p.weight).unwrap_or(hi) * LADDER_STEP;
        points.extend(input.solve_all(&[hi, hi * LADDER_STEP])?);
    }
    hi = points.last().map(|p| p.weight).unwrap_or(hi);
    lo = lo.min(hi);
    let missing = s.min_points.saturating_sub(points.len());
    let mut fill: Vec<f64> = (1..=missing)
        .map(|i| lo * (hi / lo).powf((i as f64 - 0.5) / missing as f64))
        .collect();
    sort_by_weight(&mut points);
    let target = s.s_tri_nox_share * input.nox_0_g;
    fill.extend(first_search_steps(&points, s, input.nox_0_g, target));
    fill.sort_by(f64::total_cmp);
    fill.dedup();
    points.extend(input.solve_all(&fill)?);
    sort_by_weight(&mut points);
    let square = argmin_nox(&points);
    let reachable = points[square].nox_g <= target;
    Ok(Front {
        star: 0,
        square,
        triangle: None,
        triangle_h2_g: points[square].h2_g,
        triangle_nox_g: points[square].nox_g,
        triangle_reachable: reachable,
        points,
    })
}

/// The first step of the S▲ and S⁻⁻ searches on the ladder's points, solved
/// with the fill points (one family, in parallel) instead of one after the
/// other in the searches.
fn first_search_steps(
    points: &[OperatingPoint],
    s: &SweepSettings,
    nox_0_g: f64,
    target: f64,
) -> Vec<f64> {
    [
        (target, s.target_tolerance),
        (nox_0_g, s.equal_nox_tolerance),
    ]
    .into_iter()
    .filter_map(|(t, tol)| {
        let (a, b) = unresolved_bracket(points, t, tol)?;
        Some(Bracketing::new().next(&points[a], &points[b], t))
    })
    .collect()
}

/// Which of the searches after the sweep to run.
#[derive(Clone, Copy, PartialEq)]
enum Search {
    Triangle,
    EqualNox,
    Both,
}

/// S▲ (when reachable; [`find_triangle`]) and then the points near NOx₀
/// ([`refine_at_nox`]), as `which` says.
fn searches(
    solve: &Solve,
    s: &SweepSettings,
    front: &mut Front,
    nox_0_g: f64,
    target: f64,
    which: Search,
) -> Result<(), OcpError> {
    if which != Search::EqualNox && front.triangle_reachable {
        find_triangle(solve, s, front, target)?;
    }
    if which != Search::Triangle {
        let (tol, max) = (s.equal_nox_tolerance, s.equal_nox_max_refinements);
        refine_with(solve, front, nox_0_g, tol, max)?;
    }
    Ok(())
}

/// The S▲ and S⁻⁻ searches run side by side (`rayon::join`: on two threads
/// when one is free, else one after the other), each on its own copy of the
/// front; returns the points they solved. The sequential searches ask for
/// the same weights unless a point of one search changes the other's
/// bracket; then they solve what they miss. A search that fails here is
/// left to fail in the sequential pass.
fn solve_ahead(
    input: &SweepInput,
    s: &SweepSettings,
    front: &Front,
    target: f64,
) -> Vec<OperatingPoint> {
    let solve = |w: f64| input.solve(w);
    let run = |which| {
        let mut copy = front.clone();
        match searches(&solve, s, &mut copy, input.nox_0_g, target, which) {
            Ok(()) => copy.points,
            Err(_) => Vec::new(),
        }
    };
    let (tri, eq) = rayon::join(|| run(Search::Triangle), || run(Search::EqualNox));
    let new = |p: &OperatingPoint| {
        !front
            .points
            .iter()
            .any(|q| q.weight.to_bits() == p.weight.to_bits())
    };
    let mut out: Vec<OperatingPoint> = tri.into_iter().chain(eq).filter(|p| new(p)).collect();
    out.dedup_by(|a, b| a.weight.to_bits() == b.weight.to_bits());
    out
}

/// Adds points to a front near NOx = `target` by a safeguarded secant on
/// ln NOx over ln λ_N ([`bracket`]) between the two neighbouring weights
/// whose NOx brackets the target, until a point lies within `tol`·target,
/// the weights are within 0.1 % of each other (NOx jumps there: the front
/// has a gap that no weight reaches), or `max_iter` weights were solved.
/// S⁻⁻ is read off the front by linear interpolation, which overestimates H2
/// across a wide gap of a convex front; the default sweep spaces weights by
/// λ_N, not by NOx, and can leave such a gap around NOx₀. Returns the number
/// of points added.
pub fn refine_at_nox(
    input: &SweepInput,
    front: &mut Front,
    target: f64,
    tol: f64,
    max_iter: usize,
) -> Result<usize, OcpError> {
    refine_with(&|w| input.solve(w), front, target, tol, max_iter)
}

/// [`refine_at_nox`] with the weighted solve `solve`.
fn refine_with(
    solve: &Solve,
    front: &mut Front,
    target: f64,
    tol: f64,
    max_iter: usize,
) -> Result<usize, OcpError> {
    let mut added = 0;
    let mut search = Bracketing::new();
    while added < max_iter && search_step(solve, &mut search, front, target, tol)? {
        added += 1;
    }
    Ok(added)
}

/// One step of a search for NOx = `target`: solves the next weight of
/// `search` in the unresolved bracket ([`unresolved_bracket`]) and adds it
/// to the front; false (nothing solved) when there is no such bracket.
fn search_step(
    solve: &Solve,
    search: &mut Bracketing,
    front: &mut Front,
    target: f64,
    tol: f64,
) -> Result<bool, OcpError> {
    let Some((a, b)) = unresolved_bracket(&front.points, target, tol) else {
        return Ok(false);
    };
    let w = search.next(&front.points[a], &front.points[b], target);
    front.insert(solve(w)?);
    Ok(true)
}

/// The neighbouring points (a, b) whose NOx brackets `target`
/// (NOx_a > target ≥ NOx_b), unless a point lies within `tol`·target of it
/// or the two weights are within [`WEIGHT_RATIO_RESOLVED`] of each other
/// (NOx jumps there: the front has a gap that no weight reaches).
fn unresolved_bracket(pts: &[OperatingPoint], target: f64, tol: f64) -> Option<(usize, usize)> {
    if pts.iter().any(|p| (p.nox_g - target).abs() <= tol * target) {
        return None;
    }
    let b = (1..pts.len()).find(|&i| pts[i - 1].nox_g > target && pts[i].nox_g <= target)?;
    let (wa, wb) = (pts[b - 1].weight, pts[b].weight);
    (wa <= 0.0 || wb / wa >= WEIGHT_RATIO_RESOLVED).then_some((b - 1, b))
}

fn sort_by_weight(points: &mut [OperatingPoint]) {
    points.sort_by(|a, b| a.weight.total_cmp(&b.weight));
}

fn argmin_nox(points: &[OperatingPoint]) -> usize {
    (0..points.len())
        .min_by(|&a, &b| {
            points[a]
                .nox_g
                .total_cmp(&points[b].nox_g)
                .then(points[a].h2_g.total_cmp(&points[b].h2_g))
        })
        .unwrap_or(0)
}

/// Whether the last ×4 step of the ladder lowered NOx by less than `tol` (relative).
fn nox_flat(points: &[OperatingPoint], tol: f64) -> bool {
    let n = points.len();
    n >= 3 && {
        let (a, b) = (points[n - 2].nox_g, points[n - 1].nox_g);
        a - b <= tol * a.max(1e-15)
    }
}

/// S▲: the safeguarded secant of [`bracket`] for NOx(λ_N) = target, until a
/// point lies within the target tolerance; else (a gap in the front, or
/// the iterations spent) linear interpolation of H2 over NOx between the
/// bracketing points.
fn find_triangle(
    solve: &Solve,
    s: &SweepSettings,
    front: &mut Front,
    target: f64,
) -> Result<(), OcpError> {
    let mut search = Bracketing::new();
    for _ in 0..s.max_root_iterations {
        let pts = &front.points;
        if let Some(i) = pts
            .iter()
            .position(|p| (p.nox_g - target).abs() <= s.target_tolerance * target)
        {
            front.triangle = Some(i);
            front.triangle_h2_g = pts[i].h2_g;
            front.triangle_nox_g = pts[i].nox_g;
            return Ok(());
        }
        if !search_step(solve, &mut search, front, target, s.target_tolerance)? {
            break;
        }
    }
    let (h2, nox) = interpolate_at_nox(&front.points, target);
    front.triangle_h2_g = h2;
    front.triangle_nox_g = nox;
    Ok(())
}

/// The non-dominated points, by increasing NOx (H2 falling as NOx rises).
pub fn pareto_points(points: &[OperatingPoint]) -> Vec<&OperatingPoint> {
    let mut v: Vec<&OperatingPoint> = points.iter().collect();
    v.sort_by(|a, b| a.nox_g.total_cmp(&b.nox_g).then(a.h2_g.total_cmp(&b.h2_g)));
    let mut out: Vec<&OperatingPoint> = Vec::new();
    for p in v {
        if out.last().is_none_or(|l| p.h2_g < l.h2_g) {
            out.push(p);
        }
    }
    out
}

/// H2 at a NOx level by linear interpolation between the two neighbouring
/// front points; clamped to the front's ends. Returns (H2, NOx) of the point used,
/// or (NaN, NaN) when there is nothing to interpolate (no point, or a NaN
/// among `nox` and the points' NOx); results are checked in [`crate::evaluate`].
pub fn interpolate_at_nox(points: &[OperatingPoint], nox: f64) -> (f64, f64) {
    let f = pareto_points(points);
    let (Some(&first), Some(&last)) = (f.first(), f.last()) else {
        return (f64::NAN, f64::NAN);
    };
    if nox <= first.nox_g {
        return (first.h2_g, first.nox_g);
    }
    if nox >= last.nox_g {
        return (last.h2_g, last.nox_g);
    }
    let i = f.partition_point(|p| p.nox_g <= nox);
    if i == 0 || i == f.len() {
        return (f64::NAN, f64::NAN);
    }
    let (a, b) = (f[i - 1], f[i]);
    let t = (nox - a.nox_g) / (b.nox_g - a.nox_g);
    (a.h2_g + t * (b.h2_g - a.h2_g), nox)
}

/// The columns of a front CSV ([`FrontRow`]).
pub const FRONT_HEADER: [&str; 7] = [
    "weight",
    "h2_g",
    "nox_g",
    "h2_norm",
    "nox_norm",
    "final_soc",
    "pareto",
];

/// One row of a front CSV, `weight,h2_g,nox_g,h2_norm,nox_norm,final_soc,pareto`:
/// a solved point, normalised by the base values, and whether it is on the
/// front. Written as `%.6e` (weight), `%.6f` (`%.8f` for NOx) and `0`/`1`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrontRow {
    /// NOx weight λ_N, g H2 per g NOx.
    #[serde(serialize_with = "scientific6")]
    pub weight: f64,
    /// H2, g.
    #[serde(serialize_with = "fixed::<6, _>")]
    pub h2_g: f64,
    /// NOx, g.
    #[serde(serialize_with = "fixed::<8, _>")]
    pub nox_g: f64,
    /// H2/H2₀.
    #[serde(serialize_with = "fixed::<6, _>")]
    pub h2_norm: f64,
    /// NOx/NOx₀.
    #[serde(serialize_with = "fixed::<6, _>")]
    pub nox_norm: f64,
    /// Final SoC.
    #[serde(serialize_with = "fixed::<6, _>")]
    pub final_soc: f64,
    /// Whether the point is non-dominated (`1`; any other value reads as `0`).
    #[serde(with = "zero_one")]
    pub pareto: bool,
}

fn scientific6<S: serde::Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(&format!("{v:.6e}"))
}

fn fixed<const N: usize, S: serde::Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(&format!("{v:.N$}"))
}

/// A flag written `0`/`1`; only `1` reads as true.
mod zero_one {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &bool, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_u8(u8::from(*v))
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<bool, D::Error> {
        Ok(String::deserialize(d)? == "1")
    }
}

impl FrontRow {
    /// The row of `p`, normalised by the base values.
    pub fn new(p: &OperatingPoint, h2_0_g: f64, nox_0_g: f64, pareto: bool) -> Self {
        let (h2_norm, nox_norm) = p.normalised(h2_0_g, nox_0_g);
        Self {
            weight: p.weight,
            h2_g: p.h2_g,
            nox_g: p.nox_g,
            h2_norm,
            nox_norm,
            final_soc: p.final_soc,
            pareto,
        }
    }
}

/// Reads the rows of a front CSV; the error says what is wrong (with the
/// line), for the caller to name the file.
pub fn parse_front_csv(text: &str) -> Result<Vec<FrontRow>, String> {
    crate::csv_text::parse_rows(text)
}

impl Front {
    /// The rows of the front CSV, by increasing weight.
    pub fn rows(&self, h2_0_g: f64, nox_0_g: f64) -> Vec<FrontRow> {
        let on_front = pareto_points(&self.points);
        self.points
            .iter()
            .map(|p| {
                let pareto = on_front.iter().any(|q| std::ptr::eq(*q, p));
                FrontRow::new(p, h2_0_g, nox_0_g, pareto)
            })
            .collect()
    }

    /// The front as CSV ([`FrontRow`]s with a header), normalised by the
    /// base values, by increasing weight.
    pub fn to_csv(&self, h2_0_g: f64, nox_0_g: f64) -> String {
        let mut w = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(Vec::new());
        w.write_record(FRONT_HEADER)
            .expect("writing to memory cannot fail");
        for r in self.rows(h2_0_g, nox_0_g) {
            w.serialize(r).expect("serialising to memory cannot fail");
        }
        crate::csv_text::finish(w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(weight: f64, h2_g: f64, nox_g: f64) -> OperatingPoint {
        OperatingPoint {
            weight,
            h2_g,
            nox_g,
            final_soc: 0.6,
            j0_g: h2_g,
            forward_cost_g: h2_g,
            choices: Vec::new(),
            transitions: 0,
        }
    }

    fn front() -> Front {
        Front {
            points: vec![
                point(0.0, 100.0, 0.5),
                point(1234.5, 101.0, 0.25),
                point(5e4, 103.0, 0.3),
            ],
            star: 0,
            square: 1,
            triangle: None,
            triangle_h2_g: 101.0,
            triangle_nox_g: 0.25,
            triangle_reachable: false,
        }
    }

    #[test]
    fn the_front_csv_has_its_fixed_layout_and_reads_back() {
        let text = front().to_csv(200.0, 1.0);
        let want = "weight,h2_g,nox_g,h2_norm,nox_norm,final_soc,pareto\n\
                    0.000000e0,100.000000,0.50000000,0.500000,0.500000,0.600000,1\n\
                    1.234500e3,101.000000,0.25000000,0.505000,0.250000,0.600000,1\n\
                    5.000000e4,103.000000,0.30000000,0.515000,0.300000,0.600000,0\n";
        assert_eq!(text, want);
        let rows = parse_front_csv(&text).unwrap();
        assert_eq!(rows.len(), 3);
        assert!((rows[1].weight - 1234.5).abs() < 1e-9);
        assert!(rows[1].pareto && !rows[2].pareto);
        let e = parse_front_csv("weight,h2_g\nx,1\n").unwrap_err();
        assert!(e.contains("line"), "{e}");
    }

    #[test]
    fn interpolation_at_a_nan_nox_gives_nan_instead_of_a_panic() {
        let f = front();
        let (h2, nox) = interpolate_at_nox(&f.points, f64::NAN);
        assert!(h2.is_nan() && nox.is_nan());
        let nan = [point(0.0, 1.0, f64::NAN), point(1.0, 2.0, f64::NAN)];
        assert!(interpolate_at_nox(&nan, 0.5).0.is_nan());
        assert!(interpolate_at_nox(&[], 0.5).0.is_nan());
    }

    #[test]
    fn the_first_ladder_has_eight_rungs_four_apart_from_a_64th_of_the_reference() {
        let l = first_ladder(reference_weight(128.0, 0.5));
        assert_eq!(l.len(), 8);
        assert!((l[0] - 4.0).abs() < 1e-12);
        assert!((l[7] - 4.0 * 4f64.powi(7)).abs() < 1e-6);
        assert!((reference_weight(1.0, 0.0) - 1e12).abs() < 1.0);
    }

    #[test]
    fn the_header_constant_is_the_serialised_header() {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.serialize(FrontRow::new(&point(1.0, 1.0, 1.0), 1.0, 1.0, true))
            .unwrap();
        let text = String::from_utf8(w.into_inner().unwrap()).unwrap();
        assert_eq!(text.lines().next(), Some(FRONT_HEADER.join(",").as_str()));
    }

    /// The front of compute_front (searches with points solved ahead, side
    /// by side) is the front of the plain sequential searches, bit for bit,
    /// on every hybrid of the WLTC (coarse grid) and on a cycle where S▲ is
    /// out of reach (the highway cycle).
    #[test]
    fn solving_ahead_gives_the_bits_of_the_sequential_searches() {
        use crate::coarse_grid::{self, Setup};
        use crate::cycle::standard::{standard_cycles, wltc_class3b};
        use crate::vehicle::{Arch, VehicleParams};
        let params = VehicleParams::default();
        let s = coarse_grid::sweep();
        let highway = standard_cycles()
            .unwrap()
            .into_iter()
            .find(|c| c.name == "highway")
            .unwrap();
        let mut reachable = [false, false];
        for cycle in [wltc_class3b().unwrap(), highway] {
            for arch in Arch::HYBRIDS {
                let setup = Setup::new(&params, &cycle, arch);
                let input = setup.input(&params);
                let ahead = compute_front(&input, &s).unwrap();
                let mut plain = sweep(&input, &s).unwrap();
                let (nox_0, target) = (setup.nox_0_g, s.s_tri_nox_share * setup.nox_0_g);
                let solve = |w| input.solve(w);
                searches(&solve, &s, &mut plain, nox_0, target, Search::Both).unwrap();
                let bits = |f: &Front| {
                    let pts: Vec<[u64; 4]> = f
                        .points
                        .iter()
                        .map(|p| [p.weight, p.h2_g, p.nox_g, p.final_soc].map(f64::to_bits))
                        .collect();
                    (
                        pts,
                        f.square,
                        f.triangle,
                        f.triangle_h2_g.to_bits(),
                        f.triangle_nox_g.to_bits(),
                    )
                };
                assert_eq!(bits(&ahead), bits(&plain), "{} {arch}", cycle.name);
                assert!(plain.points.len() > 5, "the searches added points");
                reachable[usize::from(plain.triangle_reachable)] = true;
            }
        }
        assert_eq!(
            reachable,
            [true, true],
            "S▲ both reachable and out of reach"
        );
    }
}

//! The grid CSV format of measured maps (see [`Map2d::read_csv`]), parsed
//! with the line of every error.

use std::path::Path;

use super::{MapError, MAX_AXIS_POINTS};
use crate::numfmt::Num;
use crate::textfile;

#[cfg(doc)]
use super::Map2d;

/// Speeds, torques and row-major values.
pub(super) type Grid = (Vec<f64>, Vec<f64>, Vec<f64>);

/// Parses the grid: the header names the torque axis, each further line a
/// speed and one value per torque; `valid` must hold for every value.
pub(super) fn parse_grid(
    path: &Path,
    text: &str,
    valid: &dyn Fn(f64) -> bool,
    expected: &str,
) -> Result<Grid, MapError> {
    let err = |line: usize, message: String| MapError::Csv {
        file: path.to_path_buf(),
        line,
        message,
    };
    let mut rows = textfile::lines(text)
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (hline, header) = rows.next().ok_or_else(|| {
        err(
            1,
            "the file has no header; expected `speed_radps\\torque_nm,T1,T2,...`".into(),
        )
    })?;
    let (corner, axis) = header.split_once(',').unwrap_or((header, ""));
    if corner.trim() != "speed_radps\\torque_nm" {
        return Err(err(
            hline,
            format!(
                "first header cell is `{}`; expected `speed_radps\\torque_nm` (rows: speed \
                 in rad/s, columns: torque in Nm)",
                corner.trim()
            ),
        ));
    }
    let torques = parse_axis(axis, "torque axis").map_err(|m| err(hline, m))?;
    if torques.len() < 2 {
        let m = format!("{} torque column(s); expected at least 2", torques.len());
        return Err(err(hline, m));
    }
    let (mut speeds, mut values, mut last) = (Vec::new(), Vec::new(), hline);
    for (line, row) in rows {
        last = line;
        let speed = parse_row(row, &torques, speeds.last().copied(), valid, expected)
            .map_err(|m| err(line, m))?;
        if speeds.len() == MAX_AXIS_POINTS {
            return Err(err(line, format!("more than {MAX_AXIS_POINTS} speed rows")));
        }
        speeds.push(speed.0);
        values.extend(speed.1);
    }
    if speeds.len() < 2 {
        let m = format!("{} speed row(s); expected at least 2", speeds.len());
        return Err(err(last, m));
    }
    Ok((speeds, torques, values))
}

/// One row: its speed (above `previous`) and its values.
fn parse_row(
    row: &str,
    torques: &[f64],
    previous: Option<f64>,
    valid: &dyn Fn(f64) -> bool,
    expected: &str,
) -> Result<(f64, Vec<f64>), String> {
    let found = row.split(',').count();
    if found != torques.len() + 1 {
        return Err(format!(
            "found {found} cells; expected {} (a speed and one value per torque column)",
            torques.len() + 1
        ));
    }
    let mut cells = row.split(',');
    let speed = parse_cell(cells.next().unwrap_or(""), "speed")?;
    if let Some(previous) = previous.filter(|&p| speed <= p) {
        return Err(format!(
            "speed {} rad/s is not above the previous row's {} rad/s; expected strictly \
             increasing speeds",
            Num(speed),
            Num(previous)
        ));
    }
    let mut values = Vec::with_capacity(torques.len());
    for (c, &torque) in cells.zip(torques) {
        let v = parse_cell(c, "value")?;
        if !valid(v) {
            return Err(format!(
                "value {} at {} rad/s, {} Nm is invalid: expected {expected}",
                Num(v),
                Num(speed),
                Num(torque)
            ));
        }
        values.push(v);
    }
    Ok((speed, values))
}

/// The torque axis from the header cells after the corner: finite, strictly
/// increasing, at most [`MAX_AXIS_POINTS`] entries.
fn parse_axis(cells: &str, what: &str) -> Result<Vec<f64>, String> {
    let found = cells.split(',').count();
    if found > MAX_AXIS_POINTS {
        return Err(format!(
            "{found} entries in the {what}; expected at most {MAX_AXIS_POINTS}"
        ));
    }
    let axis = cells
        .split(',')
        .map(|c| parse_cell(c, what))
        .collect::<Result<Vec<_>, _>>()?;
    if let Some(i) = (1..axis.len()).find(|&i| axis[i] <= axis[i - 1]) {
        return Err(format!(
            "{what} entry {} is not above the previous {}; expected strictly increasing values",
            Num(axis[i]),
            Num(axis[i - 1])
        ));
    }
    Ok(axis)
}

fn parse_cell(cell: &str, what: &str) -> Result<f64, String> {
    let c = cell.trim();
    match c.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format!("{what} `{c}` is not a finite number")),
    }
}

#[cfg(test)]
mod tests {
    use super::super::Map2d;
    use super::*;

    #[test]
    fn map_csv_errors_name_line_and_value() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("fuel.csv");
        std::fs::write(
            &p,
            "speed_radps\\torque_nm,0,100\n100,0.1,0.5\n200,0.2,abc\n",
        )
        .unwrap();
        let e = Map2d::read_csv(&p, |v| v >= 0.0, "non-negative")
            .unwrap_err()
            .to_string();
        assert!(e.contains("fuel.csv line 3") && e.contains("`abc`"), "{e}");
        std::fs::write(&p, "speed,0,100\n").unwrap();
        let e = Map2d::read_csv(&p, |v| v >= 0.0, "non-negative")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 1") && e.contains("speed_radps\\torque_nm"),
            "{e}"
        );
        std::fs::write(
            &p,
            "speed_radps\\torque_nm,0,100\n100,0.1,-0.5\n200,0.2,0.3\n",
        )
        .unwrap();
        let e = Map2d::read_csv(&p, |v| v >= 0.0, "a non-negative fuel rate in g/s")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("-0.5") && e.contains("non-negative fuel rate"),
            "{e}"
        );
    }

    #[test]
    fn map_text_errors_name_the_line() {
        let read = |text: &str| {
            Map2d::from_csv_str(Path::new("m.csv"), text, |v| v >= 0.0, "a rate >= 0")
                .unwrap_err()
                .to_string()
        };
        let h = "speed_radps\\torque_nm,0,100";
        let cases = [
            (
                format!("{h}\n100,1,2\n100,1,2\n"),
                "m.csv line 3",
                "not above",
            ),
            (
                "speed_radps\\torque_nm,0,0\n1,1,1\n".to_string(),
                "line 1",
                "not above",
            ),
            (format!("{h}\n100,1,2\n"), "line 2", "1 speed row(s)"),
            (format!("{h}\r100,1,2\r200,1,nan\r"), "line 3", "`nan`"),
            (
                format!("{h}\n100,1,2\n200,1,-2\n"),
                "line 3",
                "value -2 at 200 rad/s, 100 Nm",
            ),
            (
                "speed_radps\\torque_nm,5\n".to_string(),
                "line 1",
                "1 torque column(s)",
            ),
        ];
        for (text, line, part) in cases {
            let e = read(&text);
            assert!(e.contains(line) && e.contains(part), "{text:?}: {e}");
        }
        let wide = format!(
            "speed_radps\\torque_nm{}\n",
            ",1".repeat(MAX_AXIS_POINTS + 1)
        );
        assert!(read(&wide).contains("at most 10000"));
    }

    #[test]
    fn a_non_utf8_map_file_names_line_and_byte() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("m.csv");
        std::fs::write(&p, b"speed_radps\\torque_nm,0,1\n1,\xff,2\n").unwrap();
        let e = Map2d::read_csv(&p, |_| true, "").unwrap_err().to_string();
        assert!(e.contains("m.csv line 2") && e.contains("0xff"), "{e}");
    }
}

//! The typeface of every figure: DejaVu Sans (assets/fonts, Bitstream Vera
//! licence), built into the binary and registered with plotters under the
//! families the charts name, so that text is measured the same way in SVG
//! and drawn in PNG without any font installed on the machine.

use super::plots::PlotError;
use plotters::style::{register_font, FontStyle};
use std::sync::OnceLock;

static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Registers the typeface once (as `sans-serif` and `serif`, normal and bold).
pub fn register() -> Result<(), PlotError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        ["sans-serif", "serif"].iter().all(|family| {
            [FontStyle::Normal, FontStyle::Bold]
                .iter()
                .all(|style| register_font(family, *style, DEJAVU_SANS).is_ok())
        })
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError::Data(
            "the built-in typeface assets/fonts/DejaVuSans.ttf is not a valid font".into(),
        ))
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_built_in_typeface_registers() {
        super::register().unwrap();
    }
}

//! PNG plots (plotters, bitmap backend, with a bundled DejaVu Sans font so no system
//! font library is needed).

pub mod model_plot;
pub mod run_plot;

use std::sync::OnceLock;

use crate::error::AppError;

/// Font family name registered for every plot.
pub const FONT: &str = "sans-serif";

/// Registers the bundled font once.
///
/// # Errors
/// If the bundled font cannot be parsed (a broken build).
pub fn ensure_font() -> Result<(), AppError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        plotters::style::register_font(
            FONT,
            plotters::style::FontStyle::Normal,
            include_bytes!("../../assets/DejaVuSans.ttf"),
        )
        .is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(AppError::Message(
            "the bundled plot font cannot be loaded".into(),
        ))
    }
}

/// Converts a plotters drawing error into an [`AppError`] naming the output file.
pub fn draw_err<E: std::fmt::Debug>(path: &std::path::Path) -> impl Fn(E) -> AppError + '_ {
    move |e| AppError::Message(format!("{}: cannot draw plot: {e:?}", path.display()))
}

/// A colour palette that stays distinguishable in print.
pub const PALETTE: [plotters::style::RGBColor; 8] = [
    plotters::style::RGBColor(31, 119, 180),
    plotters::style::RGBColor(214, 39, 40),
    plotters::style::RGBColor(44, 160, 44),
    plotters::style::RGBColor(255, 127, 14),
    plotters::style::RGBColor(148, 103, 189),
    plotters::style::RGBColor(140, 86, 75),
    plotters::style::RGBColor(227, 119, 194),
    plotters::style::RGBColor(127, 127, 127),
];

//! The font every picture uses, bundled so that labels render on a machine with no system fonts.
//!
//! DejaVu Sans (`assets/DejaVuSans.ttf`, licence in `assets/LICENSE-DejaVu.txt`) is compiled into
//! the binary and registered with plotters' ab_glyph backend as its `sans-serif` family. plotters
//! keeps fonts in a process-wide table of its own; [`FAMILY`] is the name to ask it for.

use plotters::style::FontStyle;
use std::sync::OnceLock;

/// The family name under which the bundled font is registered.
pub const FAMILY: &str = "sans-serif";

static FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// Registers the bundled font (once per process); every drawing function calls this first.
pub fn ensure_registered() -> Result<(), String> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        // The same face serves as bold and italic too: labels only need to be legible.
        [
            FontStyle::Normal,
            FontStyle::Bold,
            FontStyle::Italic,
            FontStyle::Oblique,
        ]
        .into_iter()
        .all(|s| plotters::style::register_font(FAMILY, s, FONT_BYTES).is_ok())
    });
    if ok {
        Ok(())
    } else {
        Err("the bundled font assets/DejaVuSans.ttf could not be parsed".into())
    }
}

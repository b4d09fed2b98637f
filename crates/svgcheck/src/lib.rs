//! Render check of SVG figures (tests only): parses a figure with usvg, renders it with
//! resvg/tiny-skia and reports what a reader would see wrong.
//!
//! [`check`] fails when
//! - the SVG does not parse;
//! - a `<text>` element of the source did not become a text node with glyphs (usvg drops text
//!   it has no font for, so without this the text would silently disappear);
//! - the picture is blank: fewer than [`MIN_INK`] of its pixels differ from the background
//!   (its most frequent colour), or it is all one colour;
//! - a text's absolute bounding box leaves the canvas by more than [`EDGE_TOLERANCE_PX`]
//!   (the offending text is named).
//!
//! Fonts: the system's (fontconfig directories), plus DejaVu from
//! `/usr/share/fonts/truetype/dejavu`, with `DejaVu Sans` as the `sans-serif` family that the
//! figures ask for. No font at all is an error ([`Problem::NoFont`]), not a pass.

use std::collections::HashMap;
use std::fmt;
use std::sync::{Arc, OnceLock};

use resvg::tiny_skia;
use resvg::usvg;

/// Where DejaVu is installed (Debian package `fonts-dejavu-core`).
pub const DEJAVU_DIR: &str = "/usr/share/fonts/truetype/dejavu";

/// The family used for `sans-serif`.
pub const SANS_SERIF: &str = "DejaVu Sans";

/// Least share of pixels that differ from the background (the most frequent colour) for a
/// figure not to be blank. The figures of the examples and of the `linear` and `ch4` targets
/// ink 18–60 % of their pixels (the light grid lines count); a background with a title or a
/// few marks inks well below 1 %.
pub const MIN_INK: f64 = 0.01;

/// How far (px) a text's bounding box may pass the canvas edge: glyph outlines are
/// anti-aliased to the half pixel, nothing a reader would see as cut.
pub const EDGE_TOLERANCE_PX: f32 = 0.5;

/// What is wrong with a figure.
#[derive(Debug, Clone, PartialEq)]
pub enum Problem {
    /// No font is available: text cannot be checked (install `fonts-dejavu-core`).
    NoFont,
    /// usvg rejected the SVG.
    Parse(String),
    /// The canvas has no area or could not be allocated.
    Canvas {
        /// Width \[px\].
        width: f32,
        /// Height \[px\].
        height: f32,
    },
    /// Fewer text nodes with glyphs than `<text>` elements in the source.
    TextLost {
        /// `<text>` elements in the source.
        in_source: usize,
        /// Text nodes rendered with at least one glyph.
        rendered: usize,
    },
    /// Too few pixels differ from the background, or all pixels have one colour.
    Blank {
        /// Share of non-background pixels.
        ink: f64,
        /// Distinct colours.
        colours: usize,
    },
    /// A text's absolute bounding box is not within the canvas.
    TextOutside {
        /// The text.
        text: String,
        /// Its bounding box: left, top, right, bottom \[px\].
        bbox: [f32; 4],
        /// The canvas: width, height \[px\].
        canvas: [f32; 2],
    },
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Problem::NoFont => write!(
                f,
                "no font found (install fonts-dejavu-core: {DEJAVU_DIR}); text cannot be checked"
            ),
            Problem::Parse(e) => write!(f, "SVG does not parse: {e}"),
            Problem::Canvas { width, height } => {
                write!(f, "unusable canvas {width} x {height} px")
            }
            Problem::TextLost {
                in_source,
                rendered,
            } => write!(
                f,
                "{in_source} <text> element(s) in the SVG but only {rendered} rendered with glyphs \
                 (missing font?)"
            ),
            Problem::Blank { ink, colours } => write!(
                f,
                "blank: {:.2} % of the pixels differ from the background (at least {:.0} % \
                 wanted), {colours} distinct colour(s)",
                100.0 * ink,
                100.0 * MIN_INK
            ),
            Problem::TextOutside { text, bbox, canvas } => write!(
                f,
                "text {text:?} outside the {} x {} px canvas: bounding box x {:.1}..{:.1}, \
                 y {:.1}..{:.1}",
                canvas[0], canvas[1], bbox[0], bbox[2], bbox[1], bbox[3]
            ),
        }
    }
}

/// What the check measured on a figure that passed it.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// Canvas width and height \[px\].
    pub size: [u32; 2],
    /// Share of non-background pixels.
    pub ink: f64,
    /// Distinct colours.
    pub colours: usize,
    /// Text nodes checked.
    pub texts: usize,
}

/// The font database [`check`] renders with, loaded once per process: the system's fonts and
/// DejaVu from [`DEJAVU_DIR`], with [`SANS_SERIF`] as the `sans-serif` family.
pub fn fonts() -> Arc<usvg::fontdb::Database> {
    static DB: OnceLock<Arc<usvg::fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = usvg::fontdb::Database::new();
        db.load_system_fonts();
        db.load_fonts_dir(DEJAVU_DIR);
        db.set_sans_serif_family(SANS_SERIF);
        Arc::new(db)
    })
    .clone()
}

/// The text of a text node, for messages.
fn text_of(t: &usvg::Text) -> String {
    t.chunks().iter().map(|c| c.text()).collect::<String>()
}

/// Every text node under `g`, in document order.
fn texts<'a>(g: &'a usvg::Group, out: &mut Vec<&'a usvg::Text>) {
    for n in g.children() {
        match n {
            usvg::Node::Group(c) => texts(c, out),
            usvg::Node::Text(t) => out.push(t),
            _ => {}
        }
    }
}

/// Number of `<text` elements in the SVG source.
fn source_texts(svg: &str) -> usize {
    svg.matches("<text").count()
}

/// Checks one figure: every problem found, or what was measured.
///
/// # Errors
/// Every [`Problem`] of the figure (a parse or canvas problem alone, since nothing else can be
/// checked then).
pub fn check(svg: &str) -> Result<Report, Vec<Problem>> {
    let db = fonts();
    if db.is_empty() {
        return Err(vec![Problem::NoFont]);
    }
    let opt = usvg::Options {
        fontdb: db,
        ..Default::default()
    };
    let tree = usvg::Tree::from_str(svg, &opt).map_err(|e| vec![Problem::Parse(e.to_string())])?;
    let size = tree.size();
    let (w, h) = (size.width(), size.height());
    let canvas = || {
        vec![Problem::Canvas {
            width: w,
            height: h,
        }]
    };
    let mut pixmap = tiny_skia::Pixmap::new(w.ceil() as u32, h.ceil() as u32).ok_or_else(canvas)?;
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());

    let mut problems = Vec::new();
    let mut nodes = Vec::new();
    texts(tree.root(), &mut nodes);
    let with_glyphs = nodes
        .iter()
        .filter(|t| t.flattened().has_children())
        .count();
    let in_source = source_texts(svg);
    if with_glyphs < in_source {
        problems.push(Problem::TextLost {
            in_source,
            rendered: with_glyphs,
        });
    }

    let mut counts: HashMap<[u8; 4], usize> = HashMap::new();
    for p in pixmap.pixels() {
        *counts
            .entry([p.red(), p.green(), p.blue(), p.alpha()])
            .or_default() += 1;
    }
    let total = (pixmap.width() * pixmap.height()) as usize;
    let background = counts.values().copied().max().unwrap_or(0);
    let ink = (total - background) as f64 / total.max(1) as f64;
    let colours = counts.len();
    if ink < MIN_INK || colours < 2 {
        problems.push(Problem::Blank { ink, colours });
    }

    for t in &nodes {
        let b = t.abs_bounding_box();
        let e = EDGE_TOLERANCE_PX;
        if b.left() < -e || b.top() < -e || b.right() > w + e || b.bottom() > h + e {
            problems.push(Problem::TextOutside {
                text: text_of(t),
                bbox: [b.left(), b.top(), b.right(), b.bottom()],
                canvas: [w, h],
            });
        }
    }
    if problems.is_empty() {
        Ok(Report {
            size: [pixmap.width(), pixmap.height()],
            ink,
            colours,
            texts: nodes.len(),
        })
    } else {
        Err(problems)
    }
}

/// [`check`] of many figures: `(name, svg)` → one line `name: problem` per problem, empty
/// when every figure passes. Tests collect these and assert once at the end, so one run names
/// every failing figure.
pub fn failures<'a>(figures: impl IntoIterator<Item = (&'a str, &'a str)>) -> Vec<String> {
    let mut out = Vec::new();
    for (name, svg) in figures {
        if let Err(ps) = check(svg) {
            out.extend(ps.iter().map(|p| format!("{name}: {p}")));
        }
    }
    out
}

//! Reproduction records: one format for every comparison of a computed value with the thesis.
//!
//! Every reproduction (a flutter speed from Table 5, an LCO amplitude read from Fig. 36, …) is
//! reported as a [`Record`]: what was computed, where the reference comes from, the thesis value
//! (if the thesis prints one), our value, its unit and the relative difference. Records are
//! written as JSON Lines (one object per line, fields in the fixed order
//! `id, source, thesis, ours, unit, rel_diff`, a missing value as `null`) with [`write_jsonl`],
//! and shown to humans with [`markdown_table`].
//!
//! Files are written through [`write_atomic`]: a reader sees either
//! the old file or the complete new one.

use std::io;
use std::path::Path;

use crate::atomic::write_atomic;

/// Errors raised while building or reading reproduction records.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReportError {
    /// A value of the record is NaN or infinite; JSON cannot carry it faithfully.
    #[error("record `{id}`: field `{field}` must be finite, got {value}")]
    NonFinite {
        /// The record's identifier.
        id: String,
        /// The offending field (`"ours"` or `"thesis"`).
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A line of a JSON Lines text is not a valid record.
    #[error("line {line}: not a valid record: {message}")]
    Parse {
        /// 1-based line number.
        line: usize,
        /// The JSON parser's message.
        message: String,
    },
}

/// One reproduced quantity compared with its thesis value.
///
/// Serialised (derive order = field order) as
/// `{"id":…,"source":…,"thesis":…,"ours":…,"unit":…,"rel_diff":…}`, `None` as `null`.
/// Build it with [`Record::new`], which computes `rel_diff` and rejects non-finite values.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Record {
    /// Stable identifier of the quantity, e.g. `"table5.V_F1_beta"`.
    pub id: String,
    /// Where the reference value comes from, e.g. `"Table 5"` or `"Fig. 36 (read off)"`.
    pub source: String,
    /// The thesis value, if the thesis states one.
    pub thesis: Option<f64>,
    /// Our computed value.
    pub ours: f64,
    /// Unit of `thesis` and `ours`, e.g. `"m/s"`, `"Hz"`, `"-"`.
    pub unit: String,
    /// Relative difference `(ours − thesis) / |thesis|` (a fraction, not percent).
    pub rel_diff: Option<f64>,
}

impl Record {
    /// Builds a record and computes its relative difference
    /// `rel_diff = (ours − thesis) / |thesis|`.
    ///
    /// `rel_diff` is `None` when there is no thesis value; when the thesis value is `0` it is
    /// `Some(0.0)` if `ours == 0` and `None` otherwise (the relative difference is undefined);
    /// it is also `None` if the quotient overflows.
    ///
    /// # Errors
    /// [`ReportError::NonFinite`] (naming the id) when `ours` or the thesis value is NaN or
    /// infinite: serde_json would silently write such a number as `null`.
    pub fn new(
        id: impl Into<String>,
        source: impl Into<String>,
        thesis: Option<f64>,
        ours: f64,
        unit: impl Into<String>,
    ) -> Result<Self, ReportError> {
        let id = id.into();
        if !ours.is_finite() {
            return Err(ReportError::NonFinite {
                id,
                field: "ours",
                value: ours,
            });
        }
        if let Some(t) = thesis.filter(|t| !t.is_finite()) {
            return Err(ReportError::NonFinite {
                id,
                field: "thesis",
                value: t,
            });
        }
        Ok(Self {
            id,
            source: source.into(),
            thesis,
            ours,
            unit: unit.into(),
            rel_diff: thesis.and_then(|t| rel_diff(t, ours)),
        })
    }

    /// The record as one line of JSON (no trailing newline), fields in declaration order.
    pub fn to_json_line(&self) -> String {
        // Serialising a struct of strings and floats into a String cannot fail
        // (non-finite floats become `null`, and `Record::new` rejects them anyway).
        serde_json::to_string(self).expect("a Record always serialises to JSON")
    }
}

/// `(ours − thesis) / |thesis|`, with the conventions documented on [`Record::new`].
fn rel_diff(thesis: f64, ours: f64) -> Option<f64> {
    if thesis == 0.0 {
        return (ours == 0.0).then_some(0.0);
    }
    let r = (ours - thesis) / thesis.abs();
    r.is_finite().then_some(r)
}

/// Parses JSON Lines text (as written by [`write_jsonl`]) back into records; blank lines are
/// skipped.
///
/// # Errors
/// [`ReportError::Parse`] with the 1-based line number of the first invalid line.
pub fn parse_jsonl(text: &str) -> Result<Vec<Record>, ReportError> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| {
            serde_json::from_str(l).map_err(|e| ReportError::Parse {
                line: i + 1,
                message: e.to_string(),
            })
        })
        .collect()
}

/// Writes `records` as JSON Lines (one [`Record::to_json_line`] per line, each ending in `\n`)
/// through [`write_atomic`].
///
/// # Errors
/// Any I/O error of [`write_atomic`].
pub fn write_jsonl(path: &Path, records: &[Record]) -> io::Result<()> {
    let mut text = String::new();
    for r in records {
        text.push_str(&r.to_json_line());
        text.push('\n');
    }
    write_atomic(path, text.as_bytes())
}

/// Formats `x` with `digits` significant digits, trailing zeros trimmed; scientific notation
/// (`1.2345e-7`) outside `1e-4 ≤ |x| < 1e6`.
pub fn format_sig(x: f64, digits: usize) -> String {
    let digits = digits.max(1);
    if !x.is_finite() {
        return x.to_string();
    }
    if x == 0.0 {
        return "0".to_owned();
    }
    let exp = x.abs().log10().floor() as i32;
    if (-4..6).contains(&exp) {
        let decimals = (digits as i32 - 1 - exp).max(0) as usize;
        trim_zeros(&format!("{x:.decimals$}"))
    } else {
        let s = format!("{:.*e}", digits - 1, x);
        match s.split_once('e') {
            Some((mantissa, e)) => format!("{}e{e}", trim_zeros(mantissa)),
            None => s,
        }
    }
}

/// Removes trailing zeros after a decimal point (and the point itself if nothing remains).
fn trim_zeros(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s.to_owned()
    }
}

/// Escapes text for a Markdown table cell (`|` and line breaks).
fn cell(s: &str) -> String {
    s.replace('|', "\\|").replace(['\n', '\r'], " ")
}

/// Placeholder shown in [`markdown_table`] for a missing value.
const MISSING: &str = "—";

/// A GitHub-flavoured Markdown table of `records`, one row each, with the columns
/// `id | source | thesis | ours | unit | rel. diff (%)`.
///
/// Values are shown with 6 significant digits ([`format_sig`]), the relative difference in
/// percent with 3 significant digits, and missing values as `—`.
pub fn markdown_table(records: &[Record]) -> String {
    let mut out = String::from(
        "| id | source | thesis | ours | unit | rel. diff (%) |\n\
         |---|---|---:|---:|---|---:|\n",
    );
    for r in records {
        let thesis = r
            .thesis
            .map_or_else(|| MISSING.to_owned(), |t| format_sig(t, 6));
        let rel = r
            .rel_diff
            .map_or_else(|| MISSING.to_owned(), |d| format_sig(100.0 * d, 3));
        out.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} |\n",
            cell(&r.id),
            cell(&r.source),
            thesis,
            format_sig(r.ours, 6),
            cell(&r.unit),
            rel
        ));
    }
    out
}

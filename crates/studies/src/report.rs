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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_fields_in_declared_order_and_none_is_null() {
        let r = Record::new("a.b", "Table 5", None, 1.5, "m/s").unwrap();
        assert_eq!(
            r.to_json_line(),
            r#"{"id":"a.b","source":"Table 5","thesis":null,"ours":1.5,"unit":"m/s","rel_diff":null}"#
        );
        let r = Record::new("x", "Fig. 36", Some(2.0), 2.5, "Hz").unwrap();
        assert_eq!(
            r.to_json_line(),
            r#"{"id":"x","source":"Fig. 36","thesis":2.0,"ours":2.5,"unit":"Hz","rel_diff":0.25}"#
        );
    }

    #[test]
    fn rel_diff_conventions() {
        let rd = |t, o| Record::new("r", "s", t, o, "-").unwrap().rel_diff;
        assert_eq!(rd(Some(4.0), 5.0), Some(0.25));
        // Relative to |thesis|: a negative reference keeps the sign of (ours − thesis).
        assert_eq!(rd(Some(-4.0), -3.0), Some(0.25));
        assert_eq!(rd(Some(-4.0), -5.0), Some(-0.25));
        assert_eq!(rd(None, 5.0), None);
        assert_eq!(rd(Some(0.0), 0.0), Some(0.0));
        assert_eq!(rd(Some(0.0), 1e-3), None);
        // Overflowing quotient is undefined, not infinite.
        assert_eq!(rd(Some(1e-310), 1e300), None);
    }

    #[test]
    fn non_finite_values_are_rejected_naming_the_id() {
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let e = Record::new("lco.amp", "Fig. 36", Some(1.0), v, "deg").unwrap_err();
            assert!(
                matches!(&e, ReportError::NonFinite { id, field: "ours", .. } if id == "lco.amp")
            );
            assert!(e.to_string().contains("lco.amp"));
        }
        let e = Record::new("t", "s", Some(f64::NAN), 1.0, "-").unwrap_err();
        assert!(matches!(
            e,
            ReportError::NonFinite {
                field: "thesis",
                ..
            }
        ));
    }

    #[test]
    fn jsonl_round_trip() {
        let recs = vec![
            Record::new("a", "Table 2", Some(3.0), 3.1, "m/s").unwrap(),
            Record::new("b", "none", None, -7.25e-9, "-").unwrap(),
        ];
        let text: String = recs.iter().map(|r| r.to_json_line() + "\n").collect();
        assert_eq!(parse_jsonl(&text).unwrap(), recs);
        let bad = format!("{text}{{\"id\":1}}\n");
        assert!(matches!(
            parse_jsonl(&bad),
            Err(ReportError::Parse { line: 3, .. })
        ));
    }

    #[test]
    fn jsonl_file_round_trip() {
        let dir = std::env::temp_dir().join(format!("studies-report-jsonl-{}", std::process::id()));
        let path = dir.join("out.jsonl");
        let recs = [Record::new("a", "s", Some(1.0), 1.0, "-").unwrap()];
        write_jsonl(&path, &recs).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text, recs[0].to_json_line() + "\n");
        assert_eq!(parse_jsonl(&text).unwrap(), recs);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn significant_digit_formatting() {
        assert_eq!(format_sig(5.17, 6), "5.17");
        assert_eq!(format_sig(1.0 / 3.0, 6), "0.333333");
        assert_eq!(format_sig(123456.7, 6), "123457");
        assert_eq!(format_sig(-0.000123456789, 6), "-0.000123457");
        assert_eq!(format_sig(1.5e-7, 6), "1.5e-7");
        assert_eq!(format_sig(2.5e9, 6), "2.5e9");
        assert_eq!(format_sig(0.0, 6), "0");
        assert_eq!(format_sig(100.0, 6), "100");
    }

    #[test]
    fn markdown_table_shows_missing_as_dash_and_percent() {
        let recs = [
            Record::new("V_F1|beta", "Table 5", Some(5.17), 5.2, "m/s").unwrap(),
            Record::new("amp", "Fig. 36", None, 0.125, "deg").unwrap(),
        ];
        let t = markdown_table(&recs);
        let lines: Vec<_> = t.lines().collect();
        assert_eq!(
            lines[0],
            "| id | source | thesis | ours | unit | rel. diff (%) |"
        );
        assert_eq!(lines.len(), 4);
        assert_eq!(
            lines[2],
            "| V_F1\\|beta | Table 5 | 5.17 | 5.2 | m/s | 0.58 |"
        );
        assert_eq!(lines[3], "| amp | Fig. 36 | — | 0.125 | deg | — |");
    }
}

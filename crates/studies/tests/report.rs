//! Records of reproduced quantities (`studies::report`): JSON lines, relative differences,
//! non-finite values, significant digits and the Markdown table.

use studies::report::{format_sig, markdown_table, parse_jsonl, write_jsonl, Record, ReportError};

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
        assert!(matches!(&e, ReportError::NonFinite { id, field: "ours", .. } if id == "lco.amp"));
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

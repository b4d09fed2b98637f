//! Helpers of the figure tests (`crate::common`): a well-formedness check of the SVG and look-ups of what
//! plotters' SVG backend writes (markers by colour, text positions, legend entries).

/// Minimal well-formedness check: one root `<svg …>…</svg>`, every tag closed in order.
pub fn assert_well_formed(svg: &str) {
    assert!(svg.starts_with("<svg"), "does not start with <svg");
    assert!(svg.trim_end().ends_with("</svg>"));
    let mut stack: Vec<String> = Vec::new();
    let mut rest = svg;
    while let Some(start) = rest.find('<') {
        let end = rest[start..].find('>').expect("unterminated tag") + start;
        let tag = &rest[start + 1..end];
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(stack.pop().as_deref(), Some(name.trim()), "mismatched tag");
        } else if !tag.ends_with('/') && !tag.starts_with('?') && !tag.starts_with('!') {
            let name = tag.split_whitespace().next().unwrap_or_default();
            stack.push(name.to_owned());
        }
        rest = &rest[end + 1..];
    }
    assert!(stack.is_empty(), "unclosed tags: {stack:?}");
    assert!(
        !svg.contains("NaN") && !svg.contains("inf"),
        "non-finite number"
    );
}

/// Number of circles drawn filled with / outlined in colour `hex`.
pub fn circles(svg: &str, hex: &str) -> (usize, usize) {
    let circles: Vec<_> = svg.lines().filter(|l| l.contains("<circle")).collect();
    let filled = format!(r#"fill="{hex}" stroke="none""#);
    let hollow = format!(r#"fill="none" stroke="{hex}""#);
    (
        circles.iter().filter(|l| l.contains(&filled)).count(),
        circles.iter().filter(|l| l.contains(&hollow)).count(),
    )
}

/// x positions of every text element whose content is `text`.
pub fn text_x(svg: &str, text: &str) -> Vec<f64> {
    svg.split("<text")
        .skip(1)
        .filter(|t| {
            t.split_once('>')
                .is_some_and(|(_, rest)| rest.trim_start().starts_with(text))
        })
        .filter_map(|t| {
            let x = t.split("x=\"").nth(1)?.split('"').next()?;
            x.parse().ok()
        })
        .collect()
}

/// The legend marker of the entry labelled `label`: its element (`circle` or `polygon`),
/// fill colour and, for a polygon, its corners relative to the first one (the legend row
/// moves a marker, not its shape).
pub fn legend_marker(svg: &str, label: &str) -> (String, String, Vec<(i64, i64)>) {
    let at = svg
        .find(&legend_text(label))
        .unwrap_or_else(|| panic!("no legend entry {label}"));
    let before = &svg[..at];
    let el = before
        .rmatch_indices('<')
        // One element: up to its closing bracket, not the rest of the document.
        .map(|(i, _)| before[i..].split('>').next().unwrap_or_default())
        .find(|e| {
            (e.starts_with("<circle") || e.starts_with("<polygon") || e.starts_with("<rect"))
                && !e.contains(r#"fill="none""#)
        })
        .unwrap_or_else(|| panic!("no legend marker before {label}"));
    let tag = el[1..]
        .split_whitespace()
        .next()
        .unwrap_or_default()
        .to_string();
    let fill = el
        .split(r#"fill=""#)
        .nth(1)
        .and_then(|r| r.split('"').next())
        .unwrap_or_default()
        .to_string();
    let pts: Vec<(i64, i64)> = el
        .split(r#"points=""#)
        .nth(1)
        .and_then(|r| r.split('"').next())
        .unwrap_or_default()
        .split_whitespace()
        .filter_map(|p| {
            let (x, y) = p.split_once(',')?;
            Some((x.parse().ok()?, y.parse().ok()?))
        })
        .collect();
    let rel = pts
        .iter()
        .map(|p| (p.0 - pts[0].0, p.1 - pts[0].1))
        .collect();
    (tag, fill, rel)
}

/// A legend label as plotters' SVG backend writes it: the text on a line of its own.
pub fn legend_text(label: &str) -> String {
    format!(">\n{label}\n</text>")
}

/// The stroke colour of the legend line sample right before `label`.
pub fn legend_line(svg: &str, label: &str) -> String {
    let at = svg.find(&legend_text(label)).unwrap();
    let before = &svg[..at];
    let el = before
        .rmatch_indices("<polyline")
        .map(|(i, _)| &before[i..])
        .next()
        .unwrap();
    el.split(r#"stroke=""#)
        .nth(1)
        .and_then(|r| r.split('"').next())
        .unwrap()
        .to_string()
}

/// The `width` attribute of the SVG root.
pub fn svg_width(svg: &str) -> f64 {
    svg.split("width=\"")
        .nth(1)
        .and_then(|r| r.split('"').next())
        .and_then(|w| w.parse().ok())
        .expect("an svg width")
}

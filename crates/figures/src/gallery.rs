//! Contact sheets: one self-contained HTML page showing SVG figures as thumbnails, each linking
//! to its full-size file (the reproduction's `figures.html`, a `freeplay run`'s `index.html`).
//!
//! The page has no external resources (style inline, no scripts, no fonts): it opens from the
//! output directory in any browser, offline. Every text passes through [`escape`] and every
//! link through [`href`], so a name with `<`, `&` or quotes is shown as written and cannot
//! break the page.

/// `s` with `&`, `<`, `>`, `"` and `'` replaced by character references: safe as HTML text
/// and inside a quoted attribute.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// A relative path as a link target: bytes other than `A-Z a-z 0-9 - . _ ~ /` are
/// percent-encoded (a space, `#`, `?` or `%` in a file name would otherwise change what the
/// link points to).
pub fn href(path: &str) -> String {
    let mut out = String::with_capacity(path.len());
    for b in path.bytes() {
        if b.is_ascii_alphanumeric() || matches!(b, b'-' | b'.' | b'_' | b'~' | b'/') {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

/// The caption of a figure: its file name without directory and extension
/// (`figures/fig20_A1_vgf.svg` → `fig20_A1_vgf`).
pub fn caption(path: &str) -> &str {
    let name = path.rsplit('/').next().unwrap_or(path);
    name.strip_suffix(".svg").unwrap_or(name)
}

/// Width of a thumbnail \[CSS px\].
pub const THUMB_WIDTH_PX: u32 = 320;

const STYLE: &str = "body{font-family:sans-serif;margin:1.5em;color:#222;background:#fff}\
h1{font-size:1.5em}h2{font-size:1.2em;margin-top:1.6em;border-bottom:1px solid #ccc}\
.sheet{display:flex;flex-wrap:wrap;gap:12px}\
figure{margin:0;width:320px;border:1px solid #ddd;padding:4px;background:#fff}\
figure img{width:320px;height:auto;display:block}\
figcaption{font-size:0.85em;word-break:break-all;margin-top:4px}\
.warn{color:#8a5a00}.error{color:#b00020}.failed{color:#b00020;font-weight:bold}\
table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 8px;text-align:left}";

/// A complete HTML page: `title` (escaped here) as `<title>` and `<h1>`, then `body`
/// (HTML, already escaped by the caller).
pub fn page(title: &str, body: &str) -> String {
    let t = escape(title);
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{t}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<h1>{t}</h1>\n{body}</body>\n</html>\n"
    )
}

/// The thumbnails of `figures` (relative paths of SVG files), in order: each an `<img>`
/// [`THUMB_WIDTH_PX`] wide, loaded lazily, linking to the file, captioned by [`caption`].
/// Empty for no figures.
pub fn thumbnails<S: AsRef<str>>(figures: &[S]) -> String {
    if figures.is_empty() {
        return String::new();
    }
    let mut out = String::from("<div class=\"sheet\">\n");
    for f in figures {
        let f = f.as_ref();
        let (link, cap) = (href(f), escape(caption(f)));
        out.push_str(&format!(
            "<figure><a href=\"{link}\"><img src=\"{link}\" width=\"{THUMB_WIDTH_PX}\" \
             loading=\"lazy\" alt=\"{cap}\"></a><figcaption>{cap}</figcaption></figure>\n"
        ));
    }
    out.push_str("</div>\n");
    out
}

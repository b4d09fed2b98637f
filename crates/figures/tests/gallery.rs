//! The contact sheet (`figures::gallery`): escaping, links, captions, thumbnails.

use figures::gallery::{caption, escape, href, page, thumbnails};

#[test]
fn markup_characters_are_escaped() {
    assert_eq!(escape(r#"<b>&"x"'"#), "&lt;b&gt;&amp;&quot;x&quot;&#39;");
    assert_eq!(escape("V/V_F 1.2 Å"), "V/V_F 1.2 Å");
}

#[test]
fn links_are_percent_encoded() {
    assert_eq!(href("figures/fig20_A1_vgf.svg"), "figures/fig20_A1_vgf.svg");
    assert_eq!(href("a b#?%\"<.svg"), "a%20b%23%3F%25%22%3C.svg");
    assert_eq!(href("é"), "%C3%A9");
}

#[test]
fn captions_drop_directory_and_extension() {
    assert_eq!(caption("figures/fig20_A1_vgf.svg"), "fig20_A1_vgf");
    assert_eq!(caption("flutter.vgf.svg"), "flutter.vgf");
}

/// Each figure: a lazy 320 px thumbnail linking to the file, its caption escaped; no
/// external resource anywhere on the page.
#[test]
fn thumbnails_link_to_their_files() {
    let t = thumbnails(&["figures/a<b>.svg", "c.svg"]);
    assert_eq!(t.matches("<figure>").count(), 2);
    assert!(t.contains(
        "<a href=\"figures/a%3Cb%3E.svg\"><img src=\"figures/a%3Cb%3E.svg\" width=\"320\" \
         loading=\"lazy\" alt=\"a&lt;b&gt;\"></a><figcaption>a&lt;b&gt;</figcaption>"
    ));
    assert!(thumbnails::<&str>(&[]).is_empty());
    let p = page("T & <x>", &t);
    assert!(p.starts_with("<!DOCTYPE html>"));
    assert!(p.contains("<title>T &amp; &lt;x&gt;</title>"));
    assert!(!p.contains("http://") && !p.contains("https://") && !p.contains("<script"));
}

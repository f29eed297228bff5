//! Self-contained HTML reports: a title, Markdown text (the same tables the
//! terminal shows, turned into HTML by `pulldown-cmark`) and SVG figures
//! inlined → one `index.html` string.
//!
//! Invariant: the page loads nothing: no script, no stylesheet, font or
//! image from elsewhere; its only links are the relative ones the caller
//! writes into the Markdown (`metrics.json`, a case's page). It opens the
//! same from a file, a mail attachment or a web server.

use pulldown_cmark::{html, Options, Parser};

/// One figure of a page: its caption and SVG document.
pub struct Figure {
    pub caption: String,
    pub svg: String,
}

/// The page `title` with `markdown` and then `figures`, each under its
/// caption as a third-level heading.
pub fn page(title: &str, markdown: &str, figures: &[Figure]) -> String {
    let mut out = String::with_capacity(markdown.len() * 2 + 4096);
    out.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    out.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    out.push_str(&format!("<title>{}</title>\n", escape(title)));
    out.push_str(STYLE);
    out.push_str("</head>\n<body>\n<main>\n");
    out.push_str(&format!("<h1>{}</h1>\n", escape(title)));
    out.push_str(&markdown_html(markdown));
    if !figures.is_empty() {
        out.push_str("<h2>Figures</h2>\n");
    }
    for f in figures {
        out.push_str(&format!(
            "<figure>\n<figcaption>{}</figcaption>\n{}\n</figure>\n",
            escape(&f.caption),
            inline_svg(&f.svg)
        ));
    }
    out.push_str(&format!(
        "<footer>lgnc {}</footer>\n</main>\n</body>\n</html>\n",
        escape(env!("CARGO_PKG_VERSION"))
    ));
    out
}

/// Markdown (with tables) → HTML; raw HTML in the text is escaped, not
/// passed through, so a study or case name cannot inject markup.
pub fn markdown_html(markdown: &str) -> String {
    let events = Parser::new_ext(markdown, Options::ENABLE_TABLES).map(|e| match e {
        pulldown_cmark::Event::Html(t) | pulldown_cmark::Event::InlineHtml(t) => {
            pulldown_cmark::Event::Text(t)
        }
        e => e,
    });
    let mut out = String::new();
    html::push_html(&mut out, events);
    out
}

/// An SVG document as an element of the page: without its XML prolog, and
/// scaled to the page's width.
fn inline_svg(svg: &str) -> String {
    let body = match svg.find("<svg") {
        Some(i) => &svg[i..],
        None => svg,
    };
    format!("<div class=\"figure\">{}</div>", body.trim_end())
}

/// Text as HTML character data.
pub fn escape(t: &str) -> String {
    let mut s = String::with_capacity(t.len());
    for c in t.chars() {
        match c {
            '&' => s.push_str("&amp;"),
            '<' => s.push_str("&lt;"),
            '>' => s.push_str("&gt;"),
            '"' => s.push_str("&quot;"),
            c => s.push(c),
        }
    }
    s
}

/// The page's style sheet, inline.
const STYLE: &str = "<style>
body { font-family: system-ui, sans-serif; color: #1a1a1a; background: #fff; margin: 0; }
main { max-width: 1100px; margin: 0 auto; padding: 1.5rem; }
h1 { font-size: 1.6rem; border-bottom: 2px solid #1f4e79; padding-bottom: .3rem; }
h2 { font-size: 1.3rem; margin-top: 2rem; color: #1f4e79; }
table { border-collapse: collapse; margin: .8rem 0; font-variant-numeric: tabular-nums; }
th, td { border: 1px solid #c8c8c8; padding: .25rem .6rem; }
th { background: #eef3f8; text-align: left; }
td { text-align: right; }
td:first-child { text-align: left; }
figure { margin: 1.5rem 0; }
figcaption { font-weight: 600; margin-bottom: .4rem; }
.figure svg { max-width: 100%; height: auto; }
footer { margin-top: 3rem; color: #666; font-size: .85rem; }
</style>
";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_page_escapes_names_and_inlines_figures() {
        let md = "## study <b>x</b>\n\n| a | b |\n| --- | --- |\n| 1 | 2 |\n";
        let fig = Figure {
            caption: "force & stroke".into(),
            svg: "<?xml version=\"1.0\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\"></svg>\n"
                .into(),
        };
        let p = page("t<1>", md, &[fig]);
        assert!(p.contains("<title>t&lt;1&gt;</title>"), "{p}");
        assert!(p.contains("&lt;b&gt;x&lt;/b&gt;"), "{p}");
        assert!(p.contains("<table>"), "{p}");
        assert!(
            p.contains("<figcaption>force &amp; stroke</figcaption>"),
            "{p}"
        );
        assert!(!p.contains("<?xml"), "{p}");
        assert!(p.contains("<div class=\"figure\"><svg"), "{p}");
    }
}

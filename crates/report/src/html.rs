//! `report.html`: the report document as one self-contained HTML page.
//! Figures are inlined as SVG, the style sheet is inline; nothing is loaded
//! from the network or from other files (links to the run files still work
//! when the page sits in its folder).

use crate::document::{inlines, Block, Document, Inline};

const STYLE: &str = "
body { font-family: 'DejaVu Sans', Verdana, sans-serif; max-width: 1200px; margin: 2em auto; padding: 0 1em; line-height: 1.45; color: #111; }
h1 { font-size: 1.6em; } h2 { border-bottom: 1px solid #ccc; padding-bottom: .2em; margin-top: 2em; }
table { border-collapse: collapse; margin: 1em 0; font-size: .9em; }
th, td { border: 1px solid #bbb; padding: .3em .5em; vertical-align: top; text-align: left; }
th { background: #f0f0f0; }
td.holds { background: #dff0d8; font-weight: bold; }
td.does-not-hold { background: #f8d7da; font-weight: bold; }
td.not-evaluated { background: #fff3cd; }
code, pre { font-family: 'DejaVu Sans Mono', Menlo, monospace; font-size: .9em; }
pre { background: #f6f6f6; padding: .6em; overflow-x: auto; }
figure { margin: 1.5em 0; }
figure svg, figure img { max-width: 100%; height: auto; border: 1px solid #eee; }
table { display: block; max-width: 100%; overflow-x: auto; }
figcaption { font-style: italic; margin-top: .3em; }
nav ul { columns: 2; }
";

/// Escapes text for HTML element content and attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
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

/// Plain text as HTML: escaped, and the superscripts of the report's
/// notation (`V^N`, `m^N`, `V^Δ`: a caret and the letters or digits after
/// it) as `<sup>`.
fn text_html(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if c == '^' && chars.peek().is_some_and(|n| n.is_alphanumeric()) {
            let mut sup = String::new();
            while let Some(&n) = chars.peek() {
                if !n.is_alphanumeric() {
                    break;
                }
                sup.push(n);
                chars.next();
            }
            out.push_str(&format!("<sup>{}</sup>", escape(&sup)));
        } else {
            out.push_str(&escape(c.encode_utf8(&mut [0u8; 4])));
        }
    }
    out
}

/// Inline text as HTML (link texts may hold code and strong marks).
fn inline(text: &str) -> String {
    inlines(text)
        .into_iter()
        .map(|piece| match piece {
            Inline::Text(t) => text_html(t),
            Inline::Code(t) => format!("<code>{}</code>", escape(t)),
            Inline::Strong(t) => format!("<strong>{}</strong>", text_html(t)),
            Inline::Link { text, target } => {
                format!("<a href=\"{}\">{}</a>", escape(target), inline(text))
            }
        })
        .collect()
}

/// The SVG document without any XML prolog or doctype, ready to inline.
fn inline_svg(svg: &str) -> &str {
    match svg.find("<svg") {
        Some(start) => &svg[start..],
        None => "",
    }
}

/// The document as a complete HTML page titled `title`.
pub fn render(doc: &Document, title: &str) -> String {
    let mut body = String::new();
    let mut toc = String::new();
    // The contents list goes right after the title (the first level-1
    // heading), or first when there is none.
    let mut toc_at = None;
    for block in &doc.blocks {
        match block {
            Block::Heading { level, text, id } => {
                let l = (*level).clamp(1, 4);
                if l == 2 {
                    toc.push_str(&format!(
                        "<li><a href=\"#{}\">{}</a></li>\n",
                        escape(id),
                        inline(text)
                    ));
                }
                body.push_str(&format!(
                    "<h{l} id=\"{}\">{}</h{l}>\n",
                    escape(id),
                    inline(text)
                ));
                if l == 1 && toc_at.is_none() {
                    toc_at = Some(body.len());
                }
            }
            Block::Paragraph(text) => body.push_str(&format!("<p>{}</p>\n", inline(text))),
            Block::List(items) => {
                body.push_str("<ul>\n");
                for item in items {
                    body.push_str(&format!("<li>{}</li>\n", inline(item)));
                }
                body.push_str("</ul>\n");
            }
            Block::Table { header, rows } => {
                body.push_str("<table>\n<thead><tr>");
                for h in header {
                    body.push_str(&format!("<th>{}</th>", inline(h)));
                }
                body.push_str("</tr></thead>\n<tbody>\n");
                for row in rows {
                    body.push_str("<tr>");
                    for c in row {
                        let class = match c.as_str() {
                            "holds" => " class=\"holds\"",
                            "does not hold" => " class=\"does-not-hold\"",
                            "not evaluated" => " class=\"not-evaluated\"",
                            _ => "",
                        };
                        body.push_str(&format!("<td{class}>{}</td>", inline(c)));
                    }
                    body.push_str("</tr>\n");
                }
                body.push_str("</tbody>\n</table>\n");
            }
            Block::Code(text) => body.push_str(&format!("<pre>{}</pre>\n", escape(text))),
            Block::Image { caption, src } => {
                body.push_str(&format!(
                    "<figure>\n<img src=\"{s}\" alt=\"{}\">\n<figcaption>{} (<a href=\"{s}\">PNG</a>)</figcaption>\n</figure>\n",
                    escape(&caption.replace('`', "").replace("**", "")),
                    inline(caption),
                    s = escape(src),
                ));
            }
            Block::Figure { caption, stem, svg } => {
                body.push_str(&format!(
                    "<figure>\n{}\n<figcaption>{} (<a href=\"{s}.svg\">SVG</a>, <a href=\"{s}.png\">PNG</a>)</figcaption>\n</figure>\n",
                    inline_svg(svg),
                    inline(caption),
                    s = escape(stem),
                ));
            }
        }
    }
    let nav = format!("<nav><strong>Contents</strong>\n<ul>\n{toc}</ul>\n</nav>\n");
    body.insert_str(toc_at.unwrap_or(0), &nav);
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n{body}</body>\n</html>\n",
        escape(title)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn page_is_self_contained_and_escaped() {
        let mut doc = Document::default();
        doc.heading(2, "Claims <x>", "claims");
        doc.para("a < b & `c<d>` [f](g/h.csv)");
        doc.table(
            vec!["verdict".into()],
            vec![vec!["holds".into()], vec!["does not hold".into()]],
        );
        doc.figure(
            "Fig. 5",
            "figures/fig05",
            "<?xml version=\"1.0\"?>\n<svg viewBox=\"0 0 1 1\"></svg>".into(),
        );
        let html = render(&doc, "t");
        assert!(html.starts_with("<!DOCTYPE html>"));
        assert!(html.contains("<h2 id=\"claims\">Claims &lt;x&gt;</h2>"));
        assert!(html.contains("a &lt; b &amp; <code>c&lt;d&gt;</code> <a href=\"g/h.csv\">f</a>"));
        assert!(html.contains("<td class=\"holds\">holds</td>"));
        assert!(html.contains("<td class=\"does-not-hold\">"));
        assert!(html.contains("<figure>\n<svg viewBox"));
        assert!(!html.contains("<?xml"));
        assert!(
            !html.contains("<script") && !html.contains("http://") && !html.contains("https://")
        );
    }

    #[test]
    fn contents_follow_the_title_and_notation_reads_as_in_print() {
        let mut doc = Document::default();
        doc.heading(1, "Title", "top");
        doc.para("V^N and (V^Δ)⁻¹, m^N; a ^ alone");
        doc.heading(2, "Files", "files");
        doc.list(vec!["[`run/`](run/metrics.json): files".into()]);
        doc.image("Rotor speeds of `run`", "run/rotors.png");
        let html = render(&doc, "t");
        let (title, nav) = (html.find("<h1").unwrap(), html.find("<nav>").unwrap());
        assert!(title < nav && nav < html.find("<h2").unwrap());
        assert!(html.contains("V<sup>N</sup> and (V<sup>Δ</sup>)⁻¹, m<sup>N</sup>; a ^ alone"));
        assert!(html.contains("<a href=\"run/metrics.json\"><code>run/</code></a>: files"));
        assert!(!html.contains('`'), "no literal backticks");
        assert!(html.contains("<figure>\n<img src=\"run/rotors.png\" alt=\"Rotor speeds of run\">"));
    }
}

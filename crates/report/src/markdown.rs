//! `report.md`: the report document as GitHub-flavoured Markdown. Figures
//! are linked (`figures/fig05.svg`, with the PNG beside it), not embedded.

use crate::document::{Block, Document};

/// Escapes what would break a table cell: `|` and line breaks.
fn cell(text: &str) -> String {
    text.replace('|', "\\|").replace('\n', " ")
}

/// The document as Markdown text.
pub fn render(doc: &Document) -> String {
    let mut out = String::new();
    for block in &doc.blocks {
        match block {
            Block::Heading { level, text, .. } => {
                out.push_str(&"#".repeat(usize::from(*level)));
                out.push(' ');
                out.push_str(text);
                out.push_str("\n\n");
            }
            Block::Paragraph(text) => {
                out.push_str(text);
                out.push_str("\n\n");
            }
            Block::List(items) => {
                for item in items {
                    out.push_str("- ");
                    out.push_str(&item.replace('\n', "\n  "));
                    out.push('\n');
                }
                out.push('\n');
            }
            Block::Table { header, rows } => {
                let line = |cells: &[String]| {
                    let inner: Vec<String> = cells.iter().map(|c| cell(c)).collect();
                    format!("| {} |\n", inner.join(" | "))
                };
                out.push_str(&line(header));
                out.push_str(&format!("|{}\n", "---|".repeat(header.len())));
                for row in rows {
                    out.push_str(&line(row));
                }
                out.push('\n');
            }
            Block::Code(text) => {
                out.push_str("```text\n");
                out.push_str(text.trim_end_matches('\n'));
                out.push_str("\n```\n\n");
            }
            Block::Image { caption, src } => {
                out.push_str(&format!(
                    "![{}]({src})\n\n*{}*\n\n",
                    caption.replace(['[', ']'], ""),
                    caption
                ));
            }
            Block::Figure { caption, stem, .. } => {
                out.push_str(&format!(
                    "![{}]({stem}.svg)\n\n*{}* ([SVG]({stem}.svg), [PNG]({stem}.png))\n\n",
                    caption.replace(['[', ']'], ""),
                    caption
                ));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_render_as_markdown() {
        let mut doc = Document::default();
        doc.heading(2, "Claims", "claims");
        doc.para("Some `code`.");
        doc.list(vec!["one".into(), "two".into()]);
        doc.table(
            vec!["a".into(), "b".into()],
            vec![vec!["1".into(), "x|y".into()]],
        );
        doc.code("K = [1 2]\n");
        doc.figure("Fig. 5", "figures/fig05", "<svg/>".into());
        let md = render(&doc);
        assert!(md.starts_with("## Claims\n\nSome `code`.\n\n- one\n- two\n\n"));
        assert!(md.contains("| a | b |\n|---|---|\n| 1 | x\\|y |\n"));
        assert!(md.contains("```text\nK = [1 2]\n```"));
        assert!(md.contains("![Fig. 5](figures/fig05.svg)"));
        assert!(md.contains("[PNG](figures/fig05.png)"));
    }
}

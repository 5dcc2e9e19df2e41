//! A small document model for the reproduce report, rendered twice: as
//! Markdown (`report.md`, [`crate::markdown`]) and as self-contained HTML
//! (`report.html`, [`crate::html`]), so that both carry the same text and
//! numbers.
//!
//! Text is plain Unicode with three inline marks, written as in Markdown:
//! `` `code` ``, `**strong**` and `[text](relative/link)`.

/// One block of the report.
#[derive(Debug, Clone, PartialEq)]
pub enum Block {
    /// A heading of level 1–4 with an anchor id (for the HTML table of contents).
    Heading {
        /// 1 (title) to 4.
        level: u8,
        /// The heading text.
        text: String,
        /// Anchor id: letters, digits and `-`.
        id: String,
    },
    /// A paragraph.
    Paragraph(String),
    /// A bulleted list, one item per string.
    List(Vec<String>),
    /// A table: header cells and rows of cells.
    Table {
        /// Header cells.
        header: Vec<String>,
        /// Rows, each as long as the header.
        rows: Vec<Vec<String>>,
    },
    /// Preformatted text (a matrix, a command line).
    Code(String),
    /// A figure written next to the report.
    Figure {
        /// Caption.
        caption: String,
        /// Path of the files relative to the report, without extension
        /// (`figures/fig05` → `figures/fig05.svg`, `.png`).
        stem: String,
        /// The SVG document, inlined into the HTML.
        svg: String,
    },
    /// An image file written next to the report (a run's PNG figure),
    /// shown by reference in both writers.
    Image {
        /// Caption.
        caption: String,
        /// Path of the image relative to the report.
        src: String,
    },
}

/// A document: a sequence of blocks.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Document {
    /// The blocks, in order.
    pub blocks: Vec<Block>,
}

impl Document {
    /// Appends a heading; its id is derived from `id`.
    pub fn heading(&mut self, level: u8, text: impl Into<String>, id: &str) {
        self.blocks.push(Block::Heading {
            level: level.clamp(1, 4),
            text: text.into(),
            id: anchor(id),
        });
    }

    /// Appends a paragraph.
    pub fn para(&mut self, text: impl Into<String>) {
        self.blocks.push(Block::Paragraph(text.into()));
    }

    /// Appends a list.
    pub fn list(&mut self, items: Vec<String>) {
        self.blocks.push(Block::List(items));
    }

    /// Appends a table.
    pub fn table(&mut self, header: Vec<String>, rows: Vec<Vec<String>>) {
        self.blocks.push(Block::Table { header, rows });
    }

    /// Appends preformatted text.
    pub fn code(&mut self, text: impl Into<String>) {
        self.blocks.push(Block::Code(text.into()));
    }

    /// Appends an image shown by reference (`src` relative to the report).
    pub fn image(&mut self, caption: impl Into<String>, src: impl Into<String>) {
        self.blocks.push(Block::Image {
            caption: caption.into(),
            src: src.into(),
        });
    }

    /// Appends a figure.
    pub fn figure(&mut self, caption: impl Into<String>, stem: impl Into<String>, svg: String) {
        self.blocks.push(Block::Figure {
            caption: caption.into(),
            stem: stem.into(),
            svg,
        });
    }
}

/// `text` as an anchor id: lower-case ASCII letters and digits, other runs
/// of characters as one `-`.
pub fn anchor(text: &str) -> String {
    let mut out = String::new();
    for c in text.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.ends_with('-') && !out.is_empty() {
            out.push('-');
        }
    }
    while out.ends_with('-') {
        out.pop();
    }
    out
}

/// A piece of inline text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Inline<'a> {
    /// Plain text.
    Text(&'a str),
    /// `` `code` ``.
    Code(&'a str),
    /// `**strong**`.
    Strong(&'a str),
    /// `[text](target)`.
    Link {
        /// Link text.
        text: &'a str,
        /// Target.
        target: &'a str,
    },
}

/// Splits `text` into its inline pieces. Unclosed marks are plain text.
pub fn inlines(text: &str) -> Vec<Inline<'_>> {
    let mut out = Vec::new();
    let mut rest = text;
    let mut plain_start = 0usize;
    let base = text.as_ptr() as usize;
    let offset = |s: &str| s.as_ptr() as usize - base;
    while !rest.is_empty() {
        let here = offset(rest);
        let found = if let Some(after) = rest.strip_prefix('`') {
            after.find('`').map(|end| {
                let len = 1 + end + 1;
                (Inline::Code(&after[..end]), len)
            })
        } else if let Some(after) = rest.strip_prefix("**") {
            after
                .find("**")
                .filter(|&end| end > 0)
                .map(|end| (Inline::Strong(&after[..end]), 2 + end + 2))
        } else if let Some(after) = rest.strip_prefix('[') {
            after.find("](").and_then(|mid| {
                let tail = &after[mid + 2..];
                tail.find(')').map(|end| {
                    (
                        Inline::Link {
                            text: &after[..mid],
                            target: &tail[..end],
                        },
                        1 + mid + 2 + end + 1,
                    )
                })
            })
        } else {
            None
        };
        match found {
            Some((piece, len)) => {
                if plain_start < here {
                    out.push(Inline::Text(&text[plain_start..here]));
                }
                out.push(piece);
                rest = &rest[len..];
                plain_start = offset(rest);
            }
            None => {
                let step = rest.chars().next().map_or(1, char::len_utf8);
                rest = &rest[step..];
            }
        }
    }
    if plain_start < text.len() {
        out.push(Inline::Text(&text[plain_start..]));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inline_marks_are_split() {
        assert_eq!(
            inlines("a `b|c` **d** [e](f/g.svg) h"),
            vec![
                Inline::Text("a "),
                Inline::Code("b|c"),
                Inline::Text(" "),
                Inline::Strong("d"),
                Inline::Text(" "),
                Inline::Link {
                    text: "e",
                    target: "f/g.svg"
                },
                Inline::Text(" h"),
            ]
        );
        assert_eq!(inlines("Δ̂ `open"), vec![Inline::Text("Δ̂ `open")]);
        assert_eq!(inlines(""), vec![]);
    }

    #[test]
    fn anchors_are_plain() {
        assert_eq!(anchor("Case 3: LQR + DOB"), "case-3-lqr-dob");
        assert_eq!(anchor("  paper-case1-hover "), "paper-case1-hover");
    }
}

//! The reproduction report as files: a self-contained `index.html` (figures embedded as base64 PNG, so
//! it opens offline) and a `report.md` beside the figure files, from one [`Report`] value.

use crate::atomic::write_bytes_atomic;
use crate::error::IoError;
use std::fmt::Write as _;
use std::path::Path;

/// A figure panel: its image files (relative to the report folder) and the PNG bytes to embed.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Caption under the image.
    pub caption: String,
    /// File name of the PNG, relative to the report folder (linked from report.md).
    pub png_file: String,
    /// File name of the SVG, relative to the report folder.
    pub svg_file: String,
    /// The PNG's bytes, embedded in index.html.
    pub png: Vec<u8>,
}

/// One section of the report.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Section {
    /// Heading.
    pub title: String,
    /// Paragraphs of plain text (escaped in HTML).
    pub paragraphs: Vec<String>,
    /// Panels, in order.
    pub panels: Vec<Panel>,
}

/// One row of the comparison table: the paper's value beside ours.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The quantity, in words.
    pub quantity: String,
    /// The paper's value with its error bar, as text.
    pub paper: String,
    /// Ours, as text.
    pub ours: String,
    /// The verdict (`agrees`, `does not agree`, …) with a short reason.
    pub verdict: String,
    /// Where the paper's value is and how ours is computed.
    pub note: String,
}

/// The whole report.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Report {
    /// Title.
    pub title: String,
    /// Paragraphs under the title.
    pub intro: Vec<String>,
    /// The parameters of the run, as (name, value).
    pub parameters: Vec<(String, String)>,
    /// The comparison table.
    pub rows: Vec<Row>,
    /// The figure sections, then any others.
    pub sections: Vec<Section>,
}

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// Standard base64 (RFC 4648, with `=` padding) of `bytes`.
pub fn base64(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for (k, shift) in [18, 12, 6, 0].into_iter().enumerate() {
            if k <= chunk.len() {
                out.push(char::from(ALPHABET[((n >> shift) & 63) as usize]));
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// Escapes text for HTML element content and attribute values.
pub fn escape_html(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

/// Escapes the characters that would break a markdown table cell.
fn md_cell(text: &str) -> String {
    text.replace('|', "\\|").replace('\n', " ")
}

/// The report as one self-contained HTML page.
pub fn render_html(report: &Report) -> String {
    let e = escape_html;
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}</title>\n\
         <style>\nbody{{font-family:sans-serif;max-width:1000px;margin:2em auto;padding:0 1em;line-height:1.45}}\n\
         table{{border-collapse:collapse;margin:1em 0}}td,th{{border:1px solid #bbb;padding:.3em .6em;vertical-align:top}}\n\
         th{{background:#eee}}img{{max-width:100%;height:auto}}figure{{margin:1.5em 0}}\n\
         .no{{color:#a00;font-weight:bold}}.yes{{color:#070;font-weight:bold}}\n</style>\n</head>\n<body>\n<h1>{}</h1>\n",
        e(&report.title),
        e(&report.title)
    );
    for p in &report.intro {
        let _ = writeln!(h, "<p>{}</p>", e(p));
    }
    h.push_str("<h2>The paper's numbers beside ours</h2>\n<table>\n<tr><th>quantity</th><th>paper</th><th>ours</th><th>verdict</th><th>note</th></tr>\n");
    for r in &report.rows {
        let class = if r.verdict.starts_with("agrees") {
            "yes"
        } else {
            "no"
        };
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td class=\"{class}\">{}</td><td>{}</td></tr>",
            e(&r.quantity),
            e(&r.paper),
            e(&r.ours),
            e(&r.verdict),
            e(&r.note)
        );
    }
    h.push_str("</table>\n<h2>Parameters</h2>\n<table>\n");
    for (k, v) in &report.parameters {
        let _ = writeln!(h, "<tr><th>{}</th><td>{}</td></tr>", e(k), e(v));
    }
    h.push_str("</table>\n");
    for s in &report.sections {
        let _ = writeln!(h, "<h2>{}</h2>", e(&s.title));
        for p in &s.paragraphs {
            let _ = writeln!(h, "<p>{}</p>", e(p));
        }
        for p in &s.panels {
            let _ = writeln!(
                h,
                "<figure>\n<img alt=\"{}\" src=\"data:image/png;base64,{}\">\n<figcaption>{} \
                 (files: {}, {})</figcaption>\n</figure>",
                e(&p.caption),
                base64(&p.png),
                e(&p.caption),
                e(&p.png_file),
                e(&p.svg_file)
            );
        }
    }
    h.push_str("</body>\n</html>\n");
    h
}

/// The report as markdown, the images linked by their file names.
pub fn render_markdown(report: &Report) -> String {
    let mut m = String::new();
    let _ = writeln!(m, "# {}\n", report.title);
    for p in &report.intro {
        let _ = writeln!(m, "{p}\n");
    }
    m.push_str("## The paper's numbers beside ours\n\n| quantity | paper | ours | verdict | note |\n|---|---|---|---|---|\n");
    for r in &report.rows {
        let _ = writeln!(
            m,
            "| {} | {} | {} | {} | {} |",
            md_cell(&r.quantity),
            md_cell(&r.paper),
            md_cell(&r.ours),
            md_cell(&r.verdict),
            md_cell(&r.note)
        );
    }
    m.push_str("\n## Parameters\n\n| parameter | value |\n|---|---|\n");
    for (k, v) in &report.parameters {
        let _ = writeln!(m, "| {} | {} |", md_cell(k), md_cell(v));
    }
    for s in &report.sections {
        let _ = writeln!(m, "\n## {}\n", s.title);
        for p in &s.paragraphs {
            let _ = writeln!(m, "{p}\n");
        }
        for p in &s.panels {
            let _ = writeln!(
                m,
                "![{}]({})\n\n{} ([SVG]({}))\n",
                md_cell(&p.caption),
                p.png_file,
                p.caption,
                p.svg_file
            );
        }
    }
    m
}

/// Writes `index.html` and `report.md` into `dir` (which must exist), atomically.
pub fn write_report(dir: &Path, report: &Report) -> Result<(), IoError> {
    write_bytes_atomic(&dir.join("index.html"), render_html(report).as_bytes())?;
    write_bytes_atomic(&dir.join("report.md"), render_markdown(report).as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc4648_vectors() {
        // RFC 4648 §10.
        for (input, expect) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(input.as_bytes()), expect);
        }
        assert_eq!(base64(&[0xff, 0xfe, 0xfd]), "//79");
    }

    #[test]
    fn text_is_escaped_and_images_embedded() {
        let report = Report {
            title: "a <b> & c".into(),
            rows: vec![Row {
                quantity: "x|y".into(),
                paper: "1".into(),
                ours: "2".into(),
                verdict: "does not agree".into(),
                note: "n".into(),
            }],
            sections: vec![Section {
                title: "s".into(),
                paragraphs: vec!["p".into()],
                panels: vec![Panel {
                    caption: "c".into(),
                    png_file: "f.png".into(),
                    svg_file: "f.svg".into(),
                    png: b"foo".to_vec(),
                }],
            }],
            ..Report::default()
        };
        let h = render_html(&report);
        assert!(h.contains("<h1>a &lt;b&gt; &amp; c</h1>"));
        assert!(h.contains("data:image/png;base64,Zm9v"));
        assert!(h.contains("class=\"no\""));
        let m = render_markdown(&report);
        assert!(m.contains("| x\\|y |"));
        assert!(m.contains("![c](f.png)"));
    }
}

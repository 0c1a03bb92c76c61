//! The page's frame: sections, figures, tables, the summary and the
//! navigation bar, as one self-contained HTML file (the SVG figures
//! inline, the players' data and their one small script inline, nothing
//! from the network). The markup is well-formed XML, so it can be checked
//! by any XML parser.

use std::fmt::Write as _;

use crate::output::draw::Figure;
use crate::output::page::html::escape;

/// One section of a page.
#[derive(Debug, Clone, Default)]
pub struct Section {
    /// Its anchor (`#id`); empty: numbered `s0`, `s1`, ...
    pub id: String,
    /// Heading.
    pub title: String,
    /// Its label in the navigation bar (empty: the heading up to its
    /// first ". ").
    pub nav: String,
    /// Paragraphs under the heading.
    pub text: Vec<String>,
    /// Animated drives (HTML from [`crate::output::page::anim::player`]).
    pub players: Vec<String>,
    /// Figures, in a responsive grid.
    pub figures: Vec<Figure>,
    /// Tables.
    pub tables: Vec<Table>,
}

/// A table of the page.
#[derive(Debug, Clone, Default)]
pub struct Table {
    /// What it holds (empty: no caption).
    pub caption: String,
    /// The heading cells.
    pub head: Vec<String>,
    /// The rows of cells.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// The table as plain text: the caption-less columns padded to their
    /// widest cell, text left and numbers right.
    pub fn text(&self) -> String {
        let cols = self.head.len();
        let width = |c: usize| {
            std::iter::once(&self.head[c])
                .chain(self.rows.iter().filter_map(|r| r.get(c)))
                .map(|x| x.chars().count())
                .max()
                .unwrap_or(0)
        };
        let widths: Vec<usize> = (0..cols).map(width).collect();
        let numeric = |c: usize| {
            self.rows
                .iter()
                .filter_map(|r| r.get(c))
                .all(|x| x == "-" || x.starts_with(|ch: char| ch.is_ascii_digit() || ch == '-'))
        };
        let right: Vec<bool> = (0..cols).map(numeric).collect();
        let line = |cells: &[String]| {
            let mut l = String::new();
            for (c, x) in cells.iter().enumerate().take(cols) {
                if c > 0 {
                    l.push_str("  ");
                }
                let w = widths[c];
                if right[c] {
                    let _ = write!(l, "{x:>w$}");
                } else {
                    let _ = write!(l, "{x:<w$}");
                }
            }
            l.trim_end().to_string() + "\n"
        };
        std::iter::once(line(&self.head))
            .chain(self.rows.iter().map(|r| line(r)))
            .collect()
    }
}

/// A row of the page's summary: what it is about, short, the finding in
/// numbers, and the section that shows it.
#[derive(Debug, Clone, Default)]
pub struct Finding {
    /// What the row is about, short.
    pub topic: String,
    /// The finding, in numbers.
    pub answer: String,
    /// The section's anchor.
    pub id: String,
}

/// The page's summary table, after the navigation bar: its heading, its
/// two column labels and its rows.
#[derive(Debug, Clone, Copy)]
pub struct Summary<'a> {
    /// Heading.
    pub heading: &'a str,
    /// The labels of the topic and finding columns.
    pub columns: [&'a str; 2],
    /// Rows, in order.
    pub rows: &'a [Finding],
}

const STYLE: &str = "body{font-family:sans-serif;margin:0;color:#222;line-height:1.4;background:#fafafa}\
header,main{max-width:1500px;margin:0 auto;padding:0 1.2em}\
nav{position:sticky;top:0;z-index:2;background:#f0f2f5;border-bottom:1px solid #ccc;padding:.45em 1.2em;white-space:nowrap;overflow-x:auto;font-size:.9em}\
nav a{margin-right:1em;text-decoration:none;color:#1f4e8c}\
section{scroll-margin-top:2.6em;margin-bottom:2em}\
.grid{display:grid;grid-template-columns:repeat(auto-fill,minmax(340px,1fr));gap:1em;align-items:start}\
figure{margin:0;border:1px solid #e0e0e0;padding:.4em;background:#fff}\
figure svg{width:100%;height:auto;display:block}\
figcaption{font-size:.85em;color:#444;margin-top:.3em}\
figure.player{margin:1em 0;max-width:920px}figure.wide{grid-column:1/-1}\
figure a>svg{width:auto;max-width:none}\
.bar{display:flex;gap:.6em;align-items:center;flex-wrap:wrap;margin-bottom:.3em;font-size:.9em}\
.bar input{flex:1;min-width:120px}\
.wide{overflow-x:auto}\
table{border-collapse:collapse;margin:.6em 0;font-size:.82em;background:#fff}\
caption{text-align:left;font-size:.95em;padding:.2em 0;color:#444}\
td,th{border:1px solid #bbb;padding:2px 6px;text-align:right}\
th{background:#eee}td.l,th.l{text-align:left}";

/// Figures wider than this (px) span the whole row of the grid.
const WIDE: u32 = 1100;

/// The `width` of an SVG's root element, px (0 when absent).
fn svg_width(svg: &str) -> u32 {
    svg.split_once("width=\"")
        .and_then(|(_, rest)| rest.split('"').next())
        .and_then(|w| w.parse::<f64>().ok())
        .map_or(0, |w| w as u32)
}

fn table_html(s: &mut String, t: &Table) {
    let _ = write!(s, "<div class=\"wide\"><table>");
    if !t.caption.is_empty() {
        let _ = write!(s, "<caption>{}</caption>", escape(&t.caption));
    }
    let _ = write!(s, "<tr>");
    for h in &t.head {
        let _ = write!(s, "<th>{}</th>", escape(h));
    }
    let _ = writeln!(s, "</tr>");
    for r in &t.rows {
        let _ = write!(s, "<tr>");
        for c in r {
            let _ = write!(s, "<td>{}</td>", escape(c));
        }
        let _ = writeln!(s, "</tr>");
    }
    let _ = writeln!(s, "</table></div>");
}

fn anchor(i: usize, sec: &Section) -> String {
    if sec.id.is_empty() {
        format!("s{i}")
    } else {
        sec.id.clone()
    }
}

/// The page: a header with `intro`, a navigation bar, the summary (when
/// there is one), then the sections; with players, their script once.
pub fn html(title: &str, intro: &str, summary: Option<Summary>, sections: &[Section]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "<!DOCTYPE html>");
    let _ = writeln!(s, "<html lang=\"en\">");
    let _ = writeln!(
        s,
        "<head><meta charset=\"utf-8\"/><meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/><title>{}</title><style>{STYLE}</style></head>",
        escape(title)
    );
    let _ = writeln!(s, "<body>");
    let _ = writeln!(
        s,
        "<header><h1>{}</h1><p>{}</p></header>",
        escape(title),
        escape(intro)
    );
    let summary = summary.filter(|m| !m.rows.is_empty());
    nav_html(&mut s, summary.is_some(), sections);
    if let Some(summary) = summary {
        summary_html(&mut s, &summary);
    }
    for (i, sec) in sections.iter().enumerate() {
        section_html(&mut s, i, sec);
    }
    let _ = writeln!(s, "</main>");
    if sections.iter().any(|sec| !sec.players.is_empty()) {
        let _ = writeln!(s, "<script>{}</script>", crate::output::page::anim::SCRIPT);
    }
    let _ = writeln!(s, "</body>");
    let _ = writeln!(s, "</html>");
    s
}

/// The navigation bar (a link to the summary when `with_summary`, then one
/// a section), and the main part's opening.
fn nav_html(s: &mut String, with_summary: bool, sections: &[Section]) {
    let _ = write!(s, "<nav>");
    if with_summary {
        let _ = write!(s, "<a href=\"#summary\">Summary</a>");
    }
    for (i, sec) in sections.iter().enumerate() {
        let _ = write!(
            s,
            "<a href=\"#{}\">{}</a>",
            anchor(i, sec),
            escape(if sec.nav.is_empty() {
                sec.title.split(". ").next().unwrap_or(&sec.title)
            } else {
                &sec.nav
            })
        );
    }
    let _ = writeln!(s, "</nav><main>");
}

/// The summary's section: a table of each finding, its topic linked to its
/// section.
fn summary_html(s: &mut String, summary: &Summary) {
    let _ = writeln!(
        s,
        "<section id=\"summary\"><h2>{}</h2><div class=\"wide\"><table><tr><th class=\"l\">{}</th><th class=\"l\">{}</th></tr>",
        escape(summary.heading),
        escape(summary.columns[0]),
        escape(summary.columns[1])
    );
    for a in summary.rows {
        let _ = writeln!(
            s,
            "<tr><td class=\"l\"><a href=\"#{}\">{}</a></td><td class=\"l\">{}</td></tr>",
            a.id,
            escape(&a.topic),
            escape(&a.answer)
        );
    }
    let _ = writeln!(s, "</table></div></section>");
}

/// The `i`th section: its title, paragraphs, players, figures and tables.
fn section_html(s: &mut String, i: usize, sec: &Section) {
    let _ = writeln!(s, "<section id=\"{}\">", anchor(i, sec));
    let _ = writeln!(s, "<h2>{}</h2>", escape(&sec.title));
    for p in &sec.text {
        let _ = writeln!(s, "<p>{}</p>", escape(p));
    }
    for p in &sec.players {
        let _ = writeln!(s, "{p}");
    }
    if !sec.figures.is_empty() {
        let _ = writeln!(s, "<div class=\"grid\">");
        for f in &sec.figures {
            let svg = if f.href.is_empty() {
                f.svg.trim().to_string()
            } else {
                format!("<a href=\"{}\">{}</a>", escape(&f.href), f.svg.trim())
            };
            let _ = writeln!(
                s,
                "<figure{}>{svg}<figcaption>{}</figcaption></figure>",
                if svg_width(&f.svg) >= WIDE || !f.href.is_empty() {
                    " class=\"wide\""
                } else {
                    ""
                },
                escape(&f.caption)
            );
        }
        let _ = writeln!(s, "</div>");
    }
    for t in &sec.tables {
        table_html(s, t);
    }
    let _ = writeln!(s, "</section>");
}

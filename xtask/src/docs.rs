//! The docs in the site: each `docs/NAME.md` rendered by pulldown-cmark to
//! `docs/NAME.html`, and `docs/index.html` listing them, at build time.
//!
//! - Every heading gets an id, the slug GitHub gives it (`## Motor setup` is
//!   `#motor-setup`), so that a link into a section reads the same on
//!   GitHub and in the site; an explicit `{#id}` wins.
//! - A link to another doc (`LINKS.md#the-format`, `docs/REPRODUCTION.md`)
//!   goes to its page, and a code span that names a doc (`` `docs/LINKS.md` ``)
//!   becomes a link to it.
//! - The pages carry `index.html`'s Content-Security-Policy tag, so a
//!   static host enforces the page's policy on them too. Nothing inline:
//!   table alignment is a class (`align-right`), not pulldown-cmark's
//!   `style` attribute, which that policy blocks.

use std::collections::{BTreeMap, HashMap};
use std::fmt::Write;
use std::path::Path;

use pulldown_cmark::{html, Alignment, CowStr, Event, HeadingLevel, Options, Parser, Tag, TagEnd};

use crate::proc::Result;

/// The docs in the order a reader wants them.
const ORDER: [&str; 4] = ["REPRODUCTION", "LINKS", "HARDWARE", "BENCHMARKS"];

/// One doc, rendered.
#[derive(Debug)]
pub struct Rendered {
    /// The text of its first heading, which the page shows above its
    /// contents (it is not in `body`).
    pub title: String,
    /// That heading's id.
    pub title_id: String,
    /// Its level-2 sections, `(id, text)`, for the contents.
    pub sections: Vec<(String, String)>,
    /// The HTML of its body.
    pub body: String,
}

/// Renders every `*.md` of `src` into `out` as `NAME.html`, and an
/// `index.html` that lists them. `index_html` is the page's own HTML, whose
/// Content-Security-Policy tag each doc page repeats.
pub fn write_site_docs(src: &Path, out: &Path, index_html: &str) -> Result<()> {
    let csp = csp_meta_tag(index_html)?;
    let mut sources = BTreeMap::new();
    let entries =
        std::fs::read_dir(src).map_err(|e| format!("cannot read {}: {e}", src.display()))?;
    for entry in entries.flatten() {
        let path = entry.path();
        let (Some(stem), Some("md")) = (
            path.file_stem().and_then(|s| s.to_str()),
            path.extension().and_then(|e| e.to_str()),
        ) else {
            continue;
        };
        let text = std::fs::read_to_string(&path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        sources.insert(stem.to_string(), text);
    }
    let names: Vec<&str> = sources.keys().map(String::as_str).collect();
    let mut rendered: Vec<(&str, Rendered)> = sources
        .iter()
        .map(|(name, text)| (name.as_str(), render(text, &names)))
        .collect();
    // The reader's order: the report first, then the links, the rig, the
    // figures; any other doc after them, by name.
    rendered.sort_by_key(|(name, _)| {
        let rank = ORDER.iter().position(|o| o == name).unwrap_or(ORDER.len());
        (rank, name.to_string())
    });
    let titles: Vec<(&str, &str)> = rendered
        .iter()
        .map(|(name, r)| (*name, r.title.as_str()))
        .collect();
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    for (name, doc) in &rendered {
        let html = page(csp, &titles, Some(name), doc);
        let path = out.join(format!("{name}.html"));
        std::fs::write(&path, html).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    }
    let index = page(csp, &titles, None, &index_body(&rendered));
    std::fs::write(out.join("index.html"), index)
        .map_err(|e| format!("cannot write the docs' index: {e}"))
}

/// Renders one doc. `docs` names the docs that have pages (`LINKS` for
/// `LINKS.md`): links to them are rewritten to their pages.
pub fn render(markdown: &str, docs: &[&str]) -> Rendered {
    let options =
        Options::ENABLE_TABLES | Options::ENABLE_HEADING_ATTRIBUTES | Options::ENABLE_STRIKETHROUGH;
    let events: Vec<Event> = Parser::new_ext(markdown, options).collect();
    let mut out = Vec::with_capacity(events.len());
    let mut used: HashMap<String, usize> = HashMap::new();
    let mut title = String::new();
    let mut title_id = String::new();
    let mut in_title = false;
    let mut sections = Vec::new();
    // The open heading's id, written as a link at its end.
    let mut heading_id: Option<String> = None;
    let mut links_open = 0usize;
    let mut in_head = false;
    let mut aligns: Vec<Alignment> = Vec::new();
    let mut column = 0;
    for (i, event) in events.iter().enumerate() {
        match event {
            Event::Start(Tag::Heading {
                level,
                id,
                classes,
                attrs,
            }) => {
                let text = heading_text(&events[i + 1..]);
                let id = match id {
                    Some(id) => id.to_string(),
                    None => unique(slug(&text), &mut used),
                };
                if *level == HeadingLevel::H1 && title.is_empty() {
                    title = text;
                    title_id = id;
                    in_title = true;
                    continue;
                }
                if *level == HeadingLevel::H2 {
                    sections.push((id.clone(), text));
                }
                heading_id = Some(id.clone());
                out.push(Event::Start(Tag::Heading {
                    level: *level,
                    id: Some(id.into()),
                    classes: classes.clone(),
                    attrs: attrs.clone(),
                }));
            }
            Event::End(TagEnd::Heading(_)) if in_title => in_title = false,
            _ if in_title => {}
            Event::End(TagEnd::Heading(level)) => {
                if let Some(id) = heading_id.take() {
                    out.push(Event::InlineHtml(
                        format!(" <a class=\"heading-link\" href=\"#{id}\" aria-label=\"Link to this section\">#</a>").into(),
                    ));
                }
                out.push(Event::End(TagEnd::Heading(*level)));
            }
            Event::Start(Tag::Link {
                link_type,
                dest_url,
                title,
                id,
            }) => {
                links_open += 1;
                let dest_url =
                    doc_href(dest_url, docs).map_or_else(|| dest_url.clone(), CowStr::from);
                out.push(Event::Start(Tag::Link {
                    link_type: *link_type,
                    dest_url,
                    title: title.clone(),
                    id: id.clone(),
                }));
            }
            Event::End(TagEnd::Link) => {
                links_open = links_open.saturating_sub(1);
                out.push(event.clone());
            }
            Event::Code(code) if links_open == 0 => match doc_href(code, docs) {
                Some(href) => {
                    out.push(Event::InlineHtml(format!("<a href=\"{href}\">").into()));
                    out.push(event.clone());
                    out.push(Event::InlineHtml("</a>".into()));
                }
                None => out.push(event.clone()),
            },
            // A wide table scrolls by itself, not the page.
            Event::Start(Tag::Table(columns)) => {
                aligns.clone_from(columns);
                out.push(Event::Html("<div class=\"table-scroll\">".into()));
                out.push(Event::Start(Tag::Table(vec![
                    Alignment::None;
                    columns.len()
                ])));
            }
            Event::End(TagEnd::Table) => {
                out.push(event.clone());
                out.push(Event::Html("</div>\n".into()));
            }
            Event::Start(Tag::TableHead) => {
                in_head = true;
                out.push(event.clone());
            }
            Event::End(TagEnd::TableHead) => {
                in_head = false;
                out.push(event.clone());
            }
            Event::Start(Tag::TableRow) => {
                column = 0;
                out.push(event.clone());
            }
            // The cells are written here, with their alignment as a class.
            Event::Start(Tag::TableCell) => {
                let cell = if in_head { "th" } else { "td" };
                let class = match aligns.get(column) {
                    Some(Alignment::Left) => " class=\"align-left\"",
                    Some(Alignment::Center) => " class=\"align-center\"",
                    Some(Alignment::Right) => " class=\"align-right\"",
                    _ => "",
                };
                out.push(Event::Html(format!("<{cell}{class}>").into()));
            }
            Event::End(TagEnd::TableCell) => {
                out.push(Event::Html(if in_head { "</th>" } else { "</td>" }.into()));
                column += 1;
            }
            other => out.push(other.clone()),
        }
    }
    let mut body = String::new();
    html::push_html(&mut body, out.into_iter());
    Rendered {
        title,
        title_id,
        sections,
        body,
    }
}

/// The plain text of a heading whose start precedes `rest`.
fn heading_text(rest: &[Event]) -> String {
    let mut text = String::new();
    for event in rest {
        match event {
            Event::End(TagEnd::Heading(_)) => break,
            Event::Text(t) | Event::Code(t) => text.push_str(t),
            _ => {}
        }
    }
    text
}

/// GitHub's anchor for a heading: lower case, letters, digits, `-` and
/// `_` kept, spaces made `-`, everything else dropped.
pub fn slug(text: &str) -> String {
    text.trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// `slug`, or `slug-1`, `slug-2`… for its repeats, as GitHub numbers them.
fn unique(slug: String, used: &mut HashMap<String, usize>) -> String {
    let n = used.entry(slug.clone()).or_insert(0);
    let id = if *n == 0 {
        slug.clone()
    } else {
        format!("{slug}-{n}")
    };
    *n += 1;
    id
}

/// The page of a link to a doc that has one: `LINKS.md#x`, `./LINKS.md`,
/// `docs/LINKS.md` or `../docs/LINKS.md` is `LINKS.html` (with `#x`). Any
/// other link is not a doc's.
pub fn doc_href(target: &str, docs: &[&str]) -> Option<String> {
    let (path, fragment) = match target.split_once('#') {
        Some((path, fragment)) => (path, Some(fragment)),
        None => (target, None),
    };
    let mut path = path;
    while let Some(rest) = path.strip_prefix("./").or_else(|| path.strip_prefix("../")) {
        path = rest;
    }
    let path = path.strip_prefix("docs/").unwrap_or(path);
    let name = path.strip_suffix(".md")?;
    if !docs.contains(&name) {
        return None;
    }
    Some(match fragment {
        Some(fragment) => format!("{name}.html#{fragment}"),
        None => format!("{name}.html"),
    })
}

/// `index.html`'s `<meta http-equiv="Content-Security-Policy" …>` tag, as it is.
pub fn csp_meta_tag(index_html: &str) -> Result<&str> {
    let start = index_html
        .find("<meta http-equiv=\"Content-Security-Policy\"")
        .ok_or("index.html has no Content-Security-Policy meta tag")?;
    let len = index_html[start..]
        .find('>')
        .ok_or("index.html's Content-Security-Policy tag is not closed")?;
    Ok(&index_html[start..=start + len])
}

/// Text made safe for HTML, by pulldown-cmark's own escaping.
fn escape(text: &str) -> String {
    let mut out = String::new();
    html::push_html(&mut out, std::iter::once(Event::Text(text.into())));
    out
}

/// The list of docs on `docs/index.html`.
fn index_body(docs: &[(&str, Rendered)]) -> Rendered {
    let mut body = String::from(
        "<p>The project's documents, rendered from its <code>docs/</code> folder when the site \
         is built.</p>\n<ul class=\"doc-list\">\n",
    );
    for (name, doc) in docs {
        write!(
            body,
            "<li><a href=\"{name}.html\">{}</a> <span class=\"doc-file\">docs/{name}.md</span>",
            escape(&doc.title)
        )
        .ok();
        if !doc.sections.is_empty() {
            body.push_str("<ul>");
            for (id, text) in &doc.sections {
                write!(
                    body,
                    "<li><a href=\"{name}.html#{id}\">{}</a></li>",
                    escape(text)
                )
                .ok();
            }
            body.push_str("</ul>");
        }
        body.push_str("</li>\n");
    }
    body.push_str("</ul>\n");
    Rendered {
        title: "Bowden Lab's docs".into(),
        title_id: "bowden-labs-docs".into(),
        sections: Vec::new(),
        body,
    }
}

/// A whole page: the policy, the site's stylesheets, a way back to the
/// simulator and to every doc, then the contents and the body. `current`
/// is the doc shown (`None` for the index).
fn page(csp: &str, docs: &[(&str, &str)], current: Option<&str>, doc: &Rendered) -> String {
    let mut nav = String::new();
    let here = |name: Option<&str>| {
        if name == current {
            " aria-current=\"page\""
        } else {
            ""
        }
    };
    write!(
        nav,
        "<a class=\"back\" href=\"../\">← Bowden Lab, the simulator</a>\n      <a href=\"index.html\"{}>All docs</a>",
        here(None)
    )
    .ok();
    for (name, title) in docs {
        write!(
            nav,
            "\n      <a href=\"{name}.html\"{}>{}</a>",
            here(Some(name)),
            escape(title)
        )
        .ok();
    }
    let mut contents = String::new();
    if !doc.sections.is_empty() {
        contents.push_str(
            "<nav class=\"toc\" aria-label=\"On this page\"><p class=\"toc-title\">On this page</p><ol>",
        );
        for (id, text) in &doc.sections {
            write!(contents, "<li><a href=\"#{id}\">{}</a></li>", escape(text)).ok();
        }
        contents.push_str("</ol></nav>\n");
    }
    let source = current.map_or_else(String::new, |name| {
        format!("<footer class=\"doc-footer\">Rendered from <code>docs/{name}.md</code> when the site was built.</footer>\n")
    });
    format!(
        "<!doctype html>
<html lang=\"en\">
<head>
  <meta charset=\"utf-8\">
  <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">
  {csp}
  <title>{title} · Bowden Lab</title>
  <link rel=\"icon\" href=\"../web/icon.svg\" type=\"image/svg+xml\">
  <link rel=\"stylesheet\" href=\"../web/style.css\">
  <link rel=\"stylesheet\" href=\"../web/docs.css\">
</head>
<body class=\"doc-page\">
  <header class=\"doc-head\">
    <nav class=\"doc-nav\" aria-label=\"Bowden Lab and its docs\">
      {nav}
    </nav>
  </header>
  <main class=\"doc\">
    <h1 id=\"{title_id}\">{title}</h1>
    <div class=\"doc-grid\">
{contents}<article>
{body}</article>
    </div>
{source}  </main>
</body>
</html>
",
        title = escape(&doc.title),
        title_id = doc.title_id,
        body = doc.body,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOC: &str = "# Experiment links\n\n\
        See [the report](docs/REPRODUCTION.md#table-i), [a key](LINKS.md#every-key), \
        `docs/HARDWARE.md` and [the crate](https://docs.rs/x).\n\n\
        ## The format: `v=2` & more\n\n\
        | key | default |\n|---|---:|\n| `phi_deg` | 0 |\n\n\
        ```sh\nbowden run --link 'v=2' <x>\n```\n\n\
        ## Limits\n\n## Limits\n\n### Custom {#my-id}\n";

    fn rendered() -> Rendered {
        render(DOC, &["LINKS", "REPRODUCTION", "HARDWARE"])
    }

    #[test]
    fn headings_get_the_anchors_github_gives_them() {
        let r = rendered();
        // The first heading is the page's title, above its contents.
        assert_eq!(
            (r.title.as_str(), r.title_id.as_str()),
            ("Experiment links", "experiment-links")
        );
        assert!(!r.body.contains("<h1"), "{}", r.body);
        assert!(
            r.body
                .contains("<h2 id=\"the-format-v2--more\">The format: <code>v=2</code> &amp; more"),
            "{}",
            r.body
        );
        // A repeat is numbered; an explicit id is kept.
        assert!(r.body.contains("<h2 id=\"limits\">"), "{}", r.body);
        assert!(r.body.contains("<h2 id=\"limits-1\">"), "{}", r.body);
        assert!(r.body.contains("<h3 id=\"my-id\">Custom"), "{}", r.body);
        assert!(r
            .body
            .contains("href=\"#limits-1\" aria-label=\"Link to this section\">#</a>"));
        assert_eq!(
            r.sections,
            vec![
                (
                    "the-format-v2--more".to_string(),
                    "The format: v=2 & more".to_string()
                ),
                ("limits".to_string(), "Limits".to_string()),
                ("limits-1".to_string(), "Limits".to_string()),
            ]
        );
    }

    #[test]
    fn links_to_docs_go_to_their_pages_and_others_stay() {
        let r = rendered();
        assert!(
            r.body
                .contains("<a href=\"REPRODUCTION.html#table-i\">the report</a>"),
            "{}",
            r.body
        );
        assert!(
            r.body
                .contains("<a href=\"LINKS.html#every-key\">a key</a>"),
            "{}",
            r.body
        );
        assert!(
            r.body
                .contains("<a href=\"HARDWARE.html\"><code>docs/HARDWARE.md</code></a>"),
            "{}",
            r.body
        );
        assert!(
            r.body
                .contains("<a href=\"https://docs.rs/x\">the crate</a>"),
            "{}",
            r.body
        );
        assert_eq!(
            doc_href("../docs/LINKS.md#x", &["LINKS"]).as_deref(),
            Some("LINKS.html#x")
        );
        assert_eq!(doc_href("README.md", &["LINKS"]), None);
        assert_eq!(doc_href("LINKS.md.bak", &["LINKS"]), None);
    }

    #[test]
    fn tables_align_by_class_and_code_blocks_are_escaped_so_the_csp_holds() {
        let r = rendered();
        assert!(
            r.body.contains("<div class=\"table-scroll\"><table>"),
            "{}",
            r.body
        );
        assert!(
            r.body
                .contains("<th>key</th><th class=\"align-right\">default</th>"),
            "{}",
            r.body
        );
        assert!(
            r.body
                .contains("<td><code>phi_deg</code></td><td class=\"align-right\">0</td>"),
            "{}",
            r.body
        );
        assert!(
            r.body.contains(
                "<pre><code class=\"language-sh\">bowden run --link 'v=2' &lt;x&gt;\n</code></pre>"
            ),
            "{}",
            r.body
        );
        assert!(!r.body.contains("style="), "{}", r.body);
        assert!(!r.body.contains("<script"), "{}", r.body);
    }

    #[test]
    fn the_docs_pages_carry_the_page_policy_a_way_back_and_every_section_link_resolves() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let index_html = std::fs::read_to_string(root.join("index.html")).unwrap();
        let out = std::env::temp_dir().join(format!("bowden-docs-{}", std::process::id()));
        write_site_docs(&root.join("docs"), &out, &index_html).unwrap();
        let csp = csp_meta_tag(&index_html).unwrap();
        assert!(
            csp.contains("script-src 'self'") && csp.ends_with('>'),
            "{csp}"
        );
        let mut pages: BTreeMap<String, String> = BTreeMap::new();
        for entry in std::fs::read_dir(&out).unwrap().flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            pages.insert(name, std::fs::read_to_string(entry.path()).unwrap());
        }
        std::fs::remove_dir_all(&out).ok();
        for name in [
            "index.html",
            "REPRODUCTION.html",
            "LINKS.html",
            "HARDWARE.html",
            "BENCHMARKS.html",
        ] {
            let html = pages.get(name).unwrap_or_else(|| panic!("no {name}"));
            assert!(html.contains(csp), "{name}: no CSP tag");
            assert!(
                html.contains("<a class=\"back\" href=\"../\">"),
                "{name}: no way back"
            );
            assert!(html.contains("href=\"../web/docs.css\""), "{name}");
            assert!(
                !html.contains(" style=") && !html.contains("<script"),
                "{name}: inline style or script"
            );
        }
        // Every link from one doc page to another (or within one) lands on an
        // element that has its id; no link is left to a `.md`.
        let ids = |html: &str| -> Vec<String> {
            html.split(" id=\"")
                .skip(1)
                .filter_map(|s| s.split('"').next())
                .map(String::from)
                .collect()
        };
        let mut checked = 0;
        for (name, html) in &pages {
            for href in html
                .split("href=\"")
                .skip(1)
                .filter_map(|s| s.split('"').next())
            {
                if href.contains("://") || href.starts_with("../") {
                    continue;
                }
                assert!(!href.contains(".md"), "{name}: a link to {href}");
                let (file, fragment) = href.split_once('#').unwrap_or((href, ""));
                let file = if file.is_empty() { name.as_str() } else { file };
                let target = pages
                    .get(file)
                    .unwrap_or_else(|| panic!("{name}: {href}: no page {file}"));
                if !fragment.is_empty() {
                    assert!(
                        ids(target).iter().any(|id| id == fragment),
                        "{name}: {href}: no #{fragment}"
                    );
                    checked += 1;
                }
            }
        }
        assert!(checked > 50, "only {checked} section links");
        // The anchors the report carries for each trend survive the rendering.
        assert!(ids(&pages["REPRODUCTION.html"])
            .iter()
            .any(|id| id == "trend-joule"));
    }
}

//! Hostile text in a design (the reproducers of issue 12) must stay text:
//! each output re-parses to the same entities as the plain design's.
//!
//! The hostile values are put into the loaded design directly, not through
//! `--set`, so that these tests check the writers even for text that the
//! template checks may refuse.

mod common;
use cutfold::build::{build, Built};
use cutfold::export::{self, dxf::Version, Options};
use cutfold::input::{load, Source};

/// The R12 newline injection: adds a 999 mm line on CUT_OUTER if written raw.
const DXF_INJECTION: &str =
    "x\n  0\nLINE\n  8\nCUT_OUTER\n 10\n0\n 20\n0\n 11\n999\n 21\n999\n999\nc";
/// A control character that makes XML not well-formed.
const CONTROL: &str = "a\u{1}b";
/// Markup a Markdown viewer would render as HTML, a heading or a link.
const MARKUP: &str = "# Owned\n<img src=x onerror=alert(1)>\n[click](javascript:alert(1)) *b* | c\r\n- item\n1. one &amp; <script>x</script>";

fn with_text(film: &str, description: &str) -> Built {
    let mut d = load(&Source::reference(), &[]).expect("reference loads");
    d.material.film = film.to_string();
    d.design.description = description.to_string();
    build(&d).expect("builds")
}

/// A plain design whose texts have the hostile text's shape (the same
/// characters and spaces, so the annotation wraps into the same lines).
fn plain_like(t: &str) -> Built {
    let shape: String = t
        .chars()
        .map(|c| {
            if c.is_control() || c.is_whitespace() {
                ' '
            } else {
                'x'
            }
        })
        .collect();
    with_text(&shape, &shape)
}

fn hostile() -> Vec<Built> {
    [DXF_INJECTION, CONTROL, MARKUP]
        .iter()
        .map(|t| with_text(t, t))
        .collect()
}

/// (layer, entity type) of every entity in group-code pairs, R12 or R2000.
fn dxf_entities(bytes: &[u8]) -> Vec<(String, String)> {
    let text = String::from_utf8(bytes.to_vec()).expect("DXF is UTF-8");
    let lines: Vec<&str> = text.lines().collect();
    let pairs: Vec<(&str, &str)> = lines.chunks(2).map(|c| (c[0].trim(), c[1])).collect();
    let start = pairs
        .iter()
        .position(|p| *p == ("2", "ENTITIES"))
        .expect("ENTITIES section");
    let mut out: Vec<(String, String)> = Vec::new();
    for &(code, value) in &pairs[start + 1..] {
        match code {
            "0" if value == "ENDSEC" => break,
            "0" => out.push((String::new(), value.to_string())),
            "8" => {
                if let Some(last) = out.last_mut() {
                    last.0 = value.to_string();
                }
            }
            _ => {}
        }
    }
    out.sort();
    out
}

#[test]
fn dxf_text_cannot_add_entities_in_r12_or_r2000() {
    for version in [Version::R12, Version::R2000] {
        for b in hostile() {
            let plain = plain_like(&b.design.material.film);
            let want = dxf_entities(&export::dxf::to_bytes(&plain, version).unwrap());
            let bytes = export::dxf::to_bytes(&b, version).unwrap();
            assert_eq!(
                dxf_entities(&bytes),
                want,
                "{version:?}: {:?}",
                b.design.material.film
            );
            if version == Version::R2000 {
                let d = dxf::Drawing::load(&mut bytes.as_slice()).expect("dxf crate reads it");
                assert_eq!(d.entities().count(), want.len());
            }
        }
    }
}

#[test]
fn dxf_with_hostile_text_has_the_same_entities_in_ezdxf() {
    if !common::optional_reader(
        common::python_has("ezdxf"),
        "CUTFOLD_REQUIRE_EZDXF",
        "ezdxf",
    ) {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let mut designs = Vec::new();
    for b in hostile() {
        designs.push(plain_like(&b.design.material.film));
        designs.push(b);
    }
    let mut counts = Vec::new();
    for version in [Version::R12, Version::R2000] {
        for (k, b) in designs.iter().enumerate() {
            let path = dir.path().join(format!("{k}-{version:?}.dxf"));
            std::fs::write(&path, export::dxf::to_bytes(b, version).unwrap()).unwrap();
            let script = r#"
import sys, collections, ezdxf
doc = ezdxf.readfile(sys.argv[1])
a = doc.audit()
n = collections.Counter((e.dxf.layer, e.dxftype()) for e in doc.modelspace())
long = [e.dxf.end.x for e in doc.modelspace() if e.dxftype() == "LINE" and max(e.dxf.end.x, e.dxf.start.x) > 900]
print(sorted(n.items()), len(a.errors), len(long))
"#;
            let out = std::process::Command::new("python3")
                .args(["-c", script, path.to_str().unwrap()])
                .output()
                .unwrap();
            assert!(
                out.status.success(),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
            counts.push((version, String::from_utf8_lossy(&out.stdout).to_string()));
        }
    }
    // Each hostile design next to its plain twin: the same entities.
    for pair in counts.chunks(2) {
        assert_eq!(pair[0].1, pair[1].1, "{:?}", pair[0].0);
        assert!(pair[1].1.trim_end().ends_with(" 0 0"), "{}", pair[1].1);
    }
}

/// Element names in document order, and the text of every `<text>`.
fn svg_shape(svg: &str) -> (Vec<String>, Vec<String>) {
    let doc = roxmltree::Document::parse(svg).expect("well-formed XML");
    let names = doc
        .descendants()
        .filter(|n| n.is_element())
        .map(|n| n.tag_name().name().to_string())
        .collect();
    let texts = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect();
    (names, texts)
}

#[test]
fn svg_with_hostile_text_is_well_formed_with_the_same_elements() {
    for b in hostile() {
        let (want, _) = svg_shape(&export::svg::to_string(
            &plain_like(&b.design.material.film),
            &Options::default(),
        ));
        let svg = export::svg::to_string(&b, &Options::default());
        let (names, texts) = svg_shape(&svg);
        assert_eq!(names, want, "{:?}", b.design.material.film);
        let film = &b.design.material.film;
        // The annotation (wrapped over several lines) reads as the film
        // name, control characters replaced by spaces.
        let words = |t: &str| t.split_whitespace().collect::<Vec<_>>().join(" ");
        let start = texts
            .iter()
            .position(|t| t.contains(" - cutfold "))
            .expect("title label");
        let label = words(&texts[start..].join(" "));
        let shown = words(&film.replace(|c: char| c.is_control(), " "));
        assert!(label.contains(&shown), "{label:?} vs {shown:?}");
        assert!(!label.contains('\u{1}'));
        // And the preview rasteriser reads the same file.
        let png = cutfold::export::png::to_bytes(&b, &Options::default());
        assert!(png.is_ok(), "{:?}", png.err());
    }
}

/// Headings, raw HTML, links and images in a Markdown text.
fn markdown_structure(md: &str) -> (usize, usize, usize, String) {
    use pulldown_cmark::{Event, Parser, Tag};
    let (mut headings, mut html, mut links) = (0, 0, 0);
    let mut text = String::new();
    for e in Parser::new_ext(md, pulldown_cmark::Options::ENABLE_TABLES) {
        match e {
            Event::Start(Tag::Heading { .. }) => headings += 1,
            Event::Start(Tag::Link { .. } | Tag::Image { .. }) => links += 1,
            Event::Html(_) | Event::InlineHtml(_) => html += 1,
            Event::Text(t) => text.push_str(&t),
            _ => {}
        }
    }
    (headings, html, links, text)
}

#[test]
fn build_sheet_renders_hostile_text_as_text() {
    let (h0, html0, links0, _) =
        markdown_structure(&export::buildsheet::to_string(&with_text("x", "x")));
    // One link of its own: the wiring picture.
    assert_eq!((html0, links0), (0, 1));
    let b = with_text(MARKUP, MARKUP);
    let md = export::buildsheet::to_string(&b);
    let (h, html, links, text) = markdown_structure(&md);
    assert_eq!((h, html, links), (h0, 0, links0), "{md}");
    // The words are all there, as text.
    for w in [
        "# Owned",
        "<img src=x onerror=alert(1)>",
        "[click](javascript:alert(1)) *b* | c",
        "- item 1. one &amp; <script>x</script>",
    ] {
        assert!(text.contains(w), "{w:?} not in {text:?}");
    }
    // The tables keep their cells (a `|` in the film adds none).
    let cells = |md: &str| {
        pulldown_cmark::Parser::new_ext(md, pulldown_cmark::Options::ENABLE_TABLES)
            .filter(|e| {
                matches!(
                    e,
                    pulldown_cmark::Event::Start(pulldown_cmark::Tag::TableCell)
                )
            })
            .count()
    };
    assert_eq!(
        cells(&md),
        cells(&export::buildsheet::to_string(&with_text("x", "x")))
    );
}

mod text_properties {
    use cutfold::export::text;
    use proptest::prelude::*;

    /// What a Markdown paragraph of `md` reads as, and whether it holds
    /// anything but one paragraph of plain text.
    fn rendered(md: &str) -> (String, bool) {
        use pulldown_cmark::{Event, Parser, Tag, TagEnd};
        let mut text = String::new();
        let mut markup = false;
        for e in Parser::new_ext(md, pulldown_cmark::Options::ENABLE_TABLES) {
            match e {
                Event::Text(t) => text.push_str(&t),
                Event::Start(Tag::Paragraph) | Event::End(TagEnd::Paragraph) => {}
                _ => markup = true,
            }
        }
        (text, markup)
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

        #[test]
        fn markdown_text_renders_as_itself(s in "[ -~\u{1}\n\r\téü€]{0,40}") {
            let md = text::markdown(&s);
            let (shown, markup) = rendered(&format!("{md}\n"));
            let want: String = s.chars().map(|c| if c.is_control() { ' ' } else { c }).collect();
            prop_assert!(!markup, "{s:?} -> {md:?}");
            prop_assert_eq!(shown.trim(), want.trim(), "{:?} -> {:?}", s, md);
        }

        #[test]
        fn dxf_values_are_one_line(s in "\\PC{0,300}|[\u{0}-\u{1f}\u{7f}-\u{9f}a ]{0,40}") {
            for v in [text::dxf(&s), text::dxf_r12(&s)] {
                prop_assert!(!v.chars().any(char::is_control), "{v:?}");
                prop_assert!(v.chars().count() <= text::DXF_MAX_CHARS);
            }
            prop_assert!(text::dxf_r12(&s).is_ascii());
        }

        #[test]
        fn svg_text_is_well_formed_and_reads_back(s in "\\PC{0,60}|[\u{0}-\u{1f}<>&\"'a]{0,30}") {
            let node = svg::node::Text::new(text::svg(&s));
            let xml = format!("<t>{node}</t>");
            let doc = roxmltree::Document::parse(&xml);
            prop_assert!(doc.is_ok(), "{s:?} -> {xml:?}");
            let doc = doc.unwrap();
            let back = doc.root_element().text().unwrap_or("").to_string();
            // XML parsers normalise line ends; compare without them.
            let strip = |t: &str| t.replace(['\r', '\n'], "");
            prop_assert_eq!(strip(&back), strip(&text::svg(&s)));
        }
    }
}

//! Seeded property test: mutated templates and `--set` values through the
//! library's whole build (load, build, design-rule check, every exporter
//! but the PNG) never panic; a small sample through the binary exits 0, 1
//! or 2 only and writes nothing on 2.
//!
//! The on-demand fuzz targets in fuzz/ explore the same inputs without a
//! seed or a time limit.
//!
//! Known failures, to enable once the input range checks land (they are
//! template/range checks, not exporter bugs): the seeds listed in
//! [`KNOWN_PANICS`] once panicked in `compose::check_overlaps` (i_overlay
//! "CoordinatesOutOfRange") for a NaN, ±inf or huge join `offset_mm`;
//! every number is now checked finite and in range before any work, and
//! `known_panics_are_fixed` keeps them fixed.

use cutfold::build::build;
use cutfold::export::{self, Options};
use cutfold::input::{load, Source};
use std::panic::AssertUnwindSafe;
use std::path::Path;

/// Mutated designs run by the library test.
const CASES: u64 = 600;
/// Seeds (case numbers) that panic today in template/range checks; see the
/// module docs. All are a NaN or ±inf join `offset_mm` (issue 12, item 1),
/// found by a run of `mutated_templates_never_panic` with this list empty.
const KNOWN_PANICS: &[u64] = &[152, 370, 1150, 1552, 1621, 1897, 1960];

/// Values that break naive range checks.
const NUMBERS: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "0",
    "-0.0",
    "-1",
    "1e300",
    "-1e300",
    "1e-300",
    "1e-12",
    "3.4e38",
    "0.5",
    "2",
    "1000",
    "100000",
    "9007199254740993",
    "-7",
];
/// Strings that break naive writers.
const STRINGS: &[&str] = &[
    "\"\"",
    "\"x\\n  0\\nLINE\\n  8\\nCUT_OUTER\\n\"",
    "\"a\\u0001b\"",
    "\"<img src=x onerror=alert(1)>\"",
    "\"../../etc/passwd\"",
    "\"nonexistent.part\"",
    "\"frame.centre\"",
    "[]",
    "{}",
    "1",
];
/// Keys `--set` mutations pick from.
const KEYS: &[&str] = &[
    "supply.current_a",
    "actuator.length_mm",
    "material.thickness_mm",
    "material.film",
    "design.name",
    "parts.frame.span_mm",
    "parts.frame.beam_width_mm",
    "parts.frame.wall_width_mm",
    "parts.frame.clamp_tab_mm",
    "environment.preset",
    "beam.f_snap_n",
    "model.heat",
    "joins",
    "spans",
];

fn templates() -> Vec<(String, String)> {
    let dir = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/templates"));
    let mut v: Vec<(String, String)> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().to_string(),
                std::fs::read_to_string(&p).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

/// Byte ranges of the numbers in a TOML text (roughly: runs of digits,
/// signs, points and exponents after `=`, `[` or `,`).
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = (b[i].is_ascii_digit() || b[i] == b'-')
            && i > 0
            && matches!(b[i - 1], b' ' | b'=' | b'[' | b',');
        if starts {
            let j = (i + 1..b.len())
                .find(|&j| {
                    !(b[j].is_ascii_alphanumeric() || matches!(b[j], b'.' | b'-' | b'+' | b'_'))
                })
                .unwrap_or(b.len());
            out.push((i, j));
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

/// One mutated design: (template text, --set values), from a seeded RNG.
fn mutate(rng: &mut fastrand::Rng, text: &str) -> (String, Vec<String>) {
    let mut t = text.to_string();
    let mut sets = Vec::new();
    for _ in 0..rng.usize(1..3) {
        if t.is_empty() {
            break;
        }
        // Mostly values (what users get wrong), some structure, a little
        // raw damage (which the TOML parser refuses early).
        match rng.u8(0..20) {
            0..=9 => {
                let n = numbers(&t);
                if !n.is_empty() {
                    let (a, b) = n[rng.usize(0..n.len())];
                    t.replace_range(a..b, NUMBERS[rng.usize(0..NUMBERS.len())]);
                }
            }
            10 | 11 => {
                let lines: Vec<&str> = t.lines().collect();
                let k = rng.usize(0..lines.len());
                let mut l: Vec<&str> = lines.clone();
                if rng.bool() {
                    l.remove(k);
                } else {
                    l.insert(k, lines[rng.usize(0..lines.len())]);
                }
                t = l.join("\n");
            }
            12 | 13 => {
                // A string value replaced.
                if let Some(a) = t.match_indices("= \"").map(|m| m.0).nth(rng.usize(0..8)) {
                    let end = t[a + 3..]
                        .find('"')
                        .map(|e| a + 3 + e + 1)
                        .unwrap_or(t.len());
                    t.replace_range(a + 2..end, STRINGS[rng.usize(0..STRINGS.len())]);
                }
            }
            14 => {
                let i = rng.usize(0..t.len());
                if t.is_char_boundary(i) && t.is_char_boundary(i + 1) {
                    let c = rng.u8(32..127) as char;
                    t.replace_range(i..i + 1, &c.to_string());
                }
            }
            15..=18 => {
                let key = KEYS[rng.usize(0..KEYS.len())];
                let v = if rng.bool() {
                    NUMBERS[rng.usize(0..NUMBERS.len())]
                } else {
                    STRINGS[rng.usize(0..STRINGS.len())]
                };
                sets.push(format!("{key}={v}"));
            }
            _ => {
                let i = rng.usize(0..t.len());
                if t.is_char_boundary(i) {
                    t.truncate(i);
                }
            }
        }
    }
    (t, sets)
}

/// What a design did: Ok, or the error's kind (the exit code it maps to).
#[derive(Debug, PartialEq)]
enum Outcome {
    Built,
    Refused,
}

fn run(name: &str, text: &str, sets: &[String]) -> Outcome {
    let src = Source {
        name: name.to_string(),
        text: text.to_string(),
    };
    let Ok(design) = load(&src, sets) else {
        return Outcome::Refused;
    };
    let Ok(built) = build(&design) else {
        return Outcome::Refused;
    };
    let (plan, findings) =
        cutfold::fab::drc::check_all(&built.sheet, &cutfold::fab::Profile::default(), None);
    let Some(plan) = plan else {
        return Outcome::Refused;
    };
    let opts = Options {
        formats: {
            use cutfold::export::Format::*;
            vec![Svg, Dxf, Fold, Json, Obj, Md]
        },
        ..Options::default()
    };
    match export::render(&built, &plan, &findings, &opts) {
        Ok(_) => Outcome::Built,
        Err(_) => Outcome::Refused,
    }
}

thread_local! {
    /// Whether this thread is inside [`catch`], and the panic it caught.
    static CAUGHT: std::cell::RefCell<Option<Option<String>>> = const { std::cell::RefCell::new(None) };
}

/// Runs `f`, turning a panic into its message (and location), quietly;
/// panics of other threads (other tests) are reported as usual.
fn catch<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    static HOOK: std::sync::Once = std::sync::Once::new();
    HOOK.call_once(|| {
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            let mine = CAUGHT.with(|c| {
                let mut c = c.borrow_mut();
                match c.as_mut() {
                    Some(slot) => {
                        *slot = Some(info.to_string());
                        true
                    }
                    None => false,
                }
            });
            if !mine {
                default(info);
            }
        }));
    });
    CAUGHT.with(|c| *c.borrow_mut() = Some(None));
    let r = std::panic::catch_unwind(AssertUnwindSafe(f));
    let msg = CAUGHT.with(|c| c.borrow_mut().take()).flatten();
    r.map_err(|_| msg.unwrap_or_default())
}

fn case(templates: &[(String, String)], seed: u64) -> (String, String, Vec<String>) {
    let mut rng = fastrand::Rng::with_seed(seed);
    let (name, text) = &templates[rng.usize(0..templates.len())];
    let (t, sets) = mutate(&mut rng, text);
    (name.clone(), t, sets)
}

#[test]
fn mutated_templates_never_panic() {
    let templates = templates();
    let started = std::time::Instant::now();
    // Seeds split over the cores; each case depends on its seed only.
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()) as u64;
    let results: Vec<(u64, u64, Vec<String>)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|k| {
                let templates = &templates;
                scope.spawn(move || {
                    let (mut built, mut refused) = (0, 0);
                    let mut panics = Vec::new();
                    for seed in (k..CASES).step_by(threads as usize) {
                        let (name, t, sets) = case(templates, seed);
                        match catch(|| run(&name, &t, &sets)) {
                            Ok(Outcome::Built) => built += 1,
                            Ok(Outcome::Refused) => refused += 1,
                            Err(m) => {
                                let changed: Vec<&str> = t
                                    .lines()
                                    .filter(|l| {
                                        !templates.iter().any(|(_, o)| o.lines().any(|x| x == *l))
                                    })
                                    .collect();
                                panics.push(format!(
                                    "seed {seed} ({name}, changed lines {changed:?}, --set {sets:?}): {m}"
                                ))
                            }
                        }
                    }
                    (built, refused, panics)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let built: u64 = results.iter().map(|r| r.0).sum();
    let refused: u64 = results.iter().map(|r| r.1).sum();
    let mut panics: Vec<String> = results.into_iter().flat_map(|r| r.2).collect();
    panics.sort();
    let secs = started.elapsed().as_secs_f64();
    eprintln!(
        "{CASES} mutated designs in {secs:.1} s: {built} built, {refused} refused, {} panics",
        panics.len()
    );
    assert!(
        panics.is_empty(),
        "{} panics:\n{}",
        panics.len(),
        panics.join("\n")
    );
    // Mutations that are too gentle would prove nothing, too harsh ones
    // would only test the parser.
    assert!(
        built > CASES / 20 && refused > CASES / 20,
        "{built} built, {refused} refused"
    );
}

#[test]
fn known_panics_are_fixed() {
    let templates = templates();
    for &seed in KNOWN_PANICS {
        let (name, t, sets) = case(&templates, seed);
        assert!(catch(|| run(&name, &t, &sets)).is_ok(), "seed {seed}");
    }
}

#[test]
fn mutated_templates_through_the_binary_exit_0_1_or_2_and_write_nothing_on_2() {
    let templates = templates();
    let dir = tempfile::tempdir().unwrap();
    let mut codes = [0usize; 3];
    for seed in (0..CASES).step_by(CASES as usize / 24) {
        if KNOWN_PANICS.contains(&seed) {
            continue;
        }
        let (_, t, sets) = case(&templates, seed);
        let tpl = dir.path().join(format!("{seed}.toml"));
        std::fs::write(&tpl, &t).unwrap();
        let out = dir.path().join(format!("out-{seed}"));
        let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_cutfold"));
        cmd.arg("build")
            .arg(&tpl)
            .args(["--format", "svg,dxf,json,md", "-o"])
            .arg(&out);
        for s in &sets {
            cmd.args(["--set", s]);
        }
        let o = cmd.output().unwrap();
        let code = o.status.code();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            matches!(code, Some(0..=2)),
            "seed {seed}: exit {code:?}: {err}"
        );
        let c = code.unwrap() as usize;
        codes[c] += 1;
        if c == 2 {
            assert!(
                !out.exists(),
                "seed {seed}: exit 2 but wrote {}",
                out.display()
            );
            assert!(err.starts_with("error: "), "seed {seed}: {err}");
        }
    }
    assert!(codes[0] > 0 && codes[2] > 0, "{codes:?}");
}

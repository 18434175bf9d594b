//! `cutfold serve`'s JSON API on 127.0.0.1 with an ephemeral port: bad
//! requests get a 4xx with the command line's message and the server keeps
//! serving; downloads are byte-identical to `cutfold build`; the schema
//! carries the library's ranges; the port-taken message; the rate limit.

use cutfold::serve::{self, Options};
use std::net::{Ipv4Addr, SocketAddr};
use std::process::Command;

fn start(opts: Options) -> String {
    serve::bind(Options {
        addr: SocketAddr::from((Ipv4Addr::LOCALHOST, 0)),
        ..opts
    })
    .expect("binds an ephemeral port")
    .spawn()
}

fn agent() -> ureq::Agent {
    ureq::Agent::config_builder()
        .http_status_as_error(false)
        .build()
        .into()
}

/// (status, body) of a POST with a JSON body.
fn post(url: &str, path: &str, body: &str) -> (u16, String) {
    let mut r = agent()
        .post(&format!("{url}{path}"))
        .header("content-type", "application/json")
        .send(body)
        .expect("the server answers");
    let status = r.status().as_u16();
    (status, r.body_mut().read_to_string().unwrap_or_default())
}

/// (status, bytes) of a GET.
fn get(url: &str, path: &str) -> (u16, Vec<u8>) {
    let mut r = agent()
        .get(&format!("{url}{path}"))
        .call()
        .expect("the server answers");
    let status = r.status().as_u16();
    let bytes = r
        .body_mut()
        .with_config()
        .limit(50 << 20)
        .read_to_vec()
        .unwrap_or_default();
    (status, bytes)
}

fn json(s: &str) -> serde_json::Value {
    serde_json::from_str(s).unwrap_or_else(|e| panic!("not JSON ({e}): {s}"))
}

/// What `cutfold ARGS` prints after `error: ` on stderr, and its status.
fn cli_error(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_cutfold"))
        .args(args)
        .output()
        .expect("cutfold runs");
    let err = String::from_utf8_lossy(&out.stderr);
    let line = err
        .lines()
        .find_map(|l| l.strip_prefix("error: "))
        .unwrap_or_else(|| panic!("no error line in {err:?}"))
        .to_string();
    (out.status.code().unwrap_or(-1), line)
}

#[test]
fn bad_requests_get_the_cli_message_and_the_server_keeps_serving() {
    let url = start(Options::default());
    let cases: &[(&str, &[&str])] = &[
        (
            r#"{"set":["supply.current_a=nan"]}"#,
            &["period", "--set", "supply.current_a=nan"],
        ),
        (
            r#"{"set":["supply.current_a=99"]}"#,
            &["period", "--set", "supply.current_a=99"],
        ),
        (
            r#"{"set":["supply.bogus=1"]}"#,
            &["period", "--set", "supply.bogus=1"],
        ),
        (
            r#"{"set":["parts.frame.span_mm=-3"]}"#,
            &["period", "--set", "parts.frame.span_mm=-3"],
        ),
        (r#"{"set":["noequals"]}"#, &["period", "--set", "noequals"]),
    ];
    for (body, args) in cases {
        let (status, text) = post(&url, "api/predict", body);
        assert_eq!(status, 400, "{body}: {text}");
        let (code, message) = cli_error(args);
        assert_eq!(code, 2, "{args:?}");
        assert_eq!(json(&text)["error"], message.as_str(), "{body}");
    }
    // The key of a value error comes back, for the page to put the message
    // beside its field.
    let (_, text) = post(&url, "api/build", r#"{"set":["supply.current_a=99"]}"#);
    assert_eq!(json(&text)["key"], "supply.current_a");

    // Path tricks in a template name: looked up, never opened.
    for name in [
        "../templates/oscillator.toml",
        "templates/oscillator.toml",
        "/etc/passwd",
        "oscillator/../../Cargo.toml",
        "..%2f..%2fCargo.toml",
    ] {
        let body = serde_json::json!({ "template": name }).to_string();
        let (status, text) = post(&url, "api/build", &body);
        assert_eq!(status, 404, "{name}: {text}");
        assert!(json(&text)["error"]
            .as_str()
            .unwrap()
            .starts_with("unknown template"));
        let (status, _) = get(&url, &format!("api/schema?template={name}"));
        assert_eq!(status, 404, "{name}");
    }
    for path in [
        "../Cargo.toml",
        "api/files/..%2f..%2fCargo.toml",
        "api/files/oscillator.toml",
        "api/files/oscillator.svg?template=..%2FCargo.toml",
        "templates/oscillator.toml",
        "api/../../etc/passwd",
    ] {
        let (status, body) = get(&url, path);
        assert!((400..500).contains(&status), "{path}: {status}");
        assert!(
            !String::from_utf8_lossy(&body).contains("[package]"),
            "{path}"
        );
    }
    // A profile is a built-in name, never a file.
    let (status, text) = post(&url, "api/build", r#"{"profile":"Cargo.toml"}"#);
    assert_eq!(status, 400);
    assert_eq!(json(&text)["key"], "profile");

    // A huge body, malformed JSON, unknown request fields.
    let huge = format!(
        r#"{{"set":["design.description={}"]}}"#,
        "x".repeat(200_000)
    );
    assert_eq!(post(&url, "api/build", &huge).0, 413);
    assert_eq!(post(&url, "api/build", "{not json").0, 400);
    assert_eq!(post(&url, "api/build", r#"{"current":0.5}"#).0, 422);
    assert_eq!(post(&url, "api/build", r#"{"set":[1]}"#).0, 422);
    let (status, text) = post(&url, "api/sweep", r#"{"points":100000}"#);
    assert_eq!(status, 400, "{text}");
    assert_eq!(get(&url, "api/files/oscillator.svg?bogus=1").0, 400);

    // Still serving, and right.
    let (status, text) = post(&url, "api/predict", r#"{"set":["supply.current_a=0.6"]}"#);
    assert_eq!(status, 200);
    assert!(json(&text)["headline"]
        .as_str()
        .unwrap()
        .starts_with("predicted period 4.240 s at 0.600 A"));
}

#[test]
fn downloads_are_byte_identical_to_cutfold_build() {
    let url = start(Options::default());
    let dir = tempfile::tempdir().unwrap();
    for (template, sets, profile, dxf) in [
        (
            "oscillator",
            vec!["supply.current_a=0.58", "parts.frame.wall_width_mm=18"],
            "laser",
            "r12",
        ),
        ("swimmer", vec![], "plain", "r2000"),
    ] {
        let out = dir.path().join(template);
        let mut args = vec![
            "build".to_string(),
            format!("templates/{template}.toml"),
            "--profile".into(),
            profile.into(),
            "--dxf-version".into(),
            dxf.into(),
            "-o".into(),
            out.display().to_string(),
        ];
        for s in &sets {
            args.push("--set".into());
            args.push(s.to_string());
        }
        let st = Command::new(env!("CARGO_BIN_EXE_cutfold"))
            .args(&args)
            .output()
            .unwrap();
        assert!(
            st.status.success(),
            "{}",
            String::from_utf8_lossy(&st.stderr)
        );
        let mut q = format!("template={template}&profile={profile}&dxf_version={dxf}");
        for s in &sets {
            q.push_str(&format!("&set={}", s.replace('=', "%3D")));
        }
        let mut names: Vec<String> = std::fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
            // The manifest records a folder's writes; it is not a download.
            .filter(|n| !n.ends_with(".manifest.json"))
            .collect();
        names.sort();
        assert_eq!(names.len(), 10, "{names:?}");
        for name in &names {
            let (status, bytes) = get(&url, &format!("api/files/{name}?{q}"));
            assert_eq!(status, 200, "{name}");
            let want = std::fs::read(out.join(name)).unwrap();
            assert!(
                bytes == want,
                "{template} {name}: differs from cutfold build"
            );
        }
        // And the same bytes as the library's render_all.
        let src = cutfold::serve::assets::template(template).unwrap();
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        let built = cutfold::build(&cutfold::load(&src, &sets).unwrap()).unwrap();
        let opts = cutfold::Options {
            profile: cutfold::Profile::built_in(profile).unwrap(),
            dxf_version: dxf.parse().unwrap(),
            ..Default::default()
        };
        for (name, bytes) in cutfold::export::render_all(&built, &opts).unwrap() {
            assert!(bytes == std::fs::read(out.join(&name)).unwrap(), "{name}");
        }
    }
    // The preview on the page is the SVG `cutfold build` writes.
    let (_, text) = post(
        &url,
        "api/build",
        r#"{"template":"swimmer","profile":"plain"}"#,
    );
    let svg = std::fs::read_to_string(dir.path().join("swimmer/swimmer.svg")).unwrap();
    assert_eq!(json(&text)["svg"], svg.as_str());
}

#[test]
fn schema_carries_the_library_ranges_units_and_choices() {
    let url = start(Options::default());
    let (status, body) = get(&url, "api/schema?template=oscillator");
    assert_eq!(status, 200);
    let v = json(&String::from_utf8(body).unwrap());
    let key = |k: &str| {
        v["keys"]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| e["key"] == k)
            .unwrap_or_else(|| panic!("no {k}"))
            .clone()
    };
    let i = key("supply.current_a");
    assert_eq!(
        (i["min"].as_f64(), i["max"].as_f64()),
        (Some(0.0), Some(20.0))
    );
    assert_eq!(
        (i["unit"].as_str(), i["value"].as_f64()),
        (Some("A"), Some(0.6))
    );
    let l = key("actuator.length_mm");
    assert_eq!(
        (l["min"].as_f64(), l["max"].as_f64()),
        (Some(10.0), Some(500.0))
    );
    let b = key("parts.contact_left.bias_deg");
    assert_eq!(
        (b["min"].as_f64(), b["max"].as_f64()),
        (Some(5.0), Some(90.0))
    );
    assert_eq!(b["unit"], "degrees");
    assert_eq!(
        key("environment.preset")["choices"],
        serde_json::json!(["forced-air", "water", "custom"])
    );
    assert_eq!(
        key("model.heat")["choices"],
        serde_json::json!(["eq2", "leftover"])
    );
    // Both ends of the current's range are values the CLI accepts.
    for v in ["0", "20"] {
        let body = format!(r#"{{"set":["supply.current_a={v}"]}}"#);
        let (status, text) = post(&url, "api/predict", &body);
        assert_eq!(status, 200, "{text}");
    }
}

#[test]
fn every_template_in_the_repository_is_built_in() {
    let names: Vec<&str> = serve::assets::names().collect();
    for path in std::fs::read_dir("templates").unwrap() {
        let p = path.unwrap().path();
        let stem = p.file_stem().unwrap().to_string_lossy().to_string();
        assert!(names.contains(&stem.as_str()), "{stem} is not built in");
        let t = serve::assets::template(&stem).unwrap();
        assert_eq!(t.name, format!("templates/{stem}.toml"));
        assert_eq!(t.text, std::fs::read_to_string(&p).unwrap());
    }
}

#[test]
fn the_page_asks_for_nothing_outside_the_machine() {
    for (name, text) in [
        ("index.html", serve::assets::INDEX_HTML),
        ("app.js", serve::assets::APP_JS),
        ("style.css", serve::assets::STYLE_CSS),
    ] {
        for (i, _) in text.match_indices("//") {
            let before = &text[..i];
            if before.ends_with("http:") || before.ends_with("https:") {
                assert!(
                    text[i..].starts_with("//www.w3.org/2000/svg"),
                    "{name} names an outside address at byte {i}"
                );
            }
        }
    }
    let url = start(Options::default());
    let (status, page) = get(&url, "");
    assert_eq!(status, 200);
    assert_eq!(page, serve::assets::INDEX_HTML.as_bytes());
    assert_eq!(get(&url, "app.js").1, serve::assets::APP_JS.as_bytes());
}

#[test]
fn a_taken_port_is_a_clear_error() {
    let first = serve::bind(Options {
        addr: SocketAddr::from((Ipv4Addr::LOCALHOST, 0)),
        ..Default::default()
    })
    .unwrap();
    let port = first.local_addr().port();
    let again = serve::bind(Options {
        addr: SocketAddr::from((Ipv4Addr::LOCALHOST, port)),
        ..Default::default()
    });
    assert!(matches!(again, Err(serve::ServeError::PortTaken { .. })));
    let (code, message) = cli_error(&["serve", "--port", &port.to_string()]);
    assert_eq!(code, 2);
    assert_eq!(
        message,
        format!("127.0.0.1:{port}: the port is already in use; pick another with --port N (0: any free port)")
    );
    drop(first);
}

#[test]
fn the_rate_limit_answers_429_and_the_page_still_loads() {
    let url = start(Options {
        rate_per_s: 0.5,
        burst: 3.0,
        ..Default::default()
    });
    let codes: Vec<u16> = (0..5).map(|_| get(&url, "api/templates").0).collect();
    assert_eq!(codes, [200, 200, 200, 429, 429]);
    assert_eq!(get(&url, "").0, 200);
}

#[test]
fn design_rule_findings_are_placed_on_the_sheet_and_block_downloads() {
    let url = start(Options::default());
    let sets = r#"["parts.frame.slot_length_mm=8","parts.frame.slot_width_mm=0.5"]"#;
    let (status, text) = post(
        &url,
        "api/build",
        &format!(r#"{{"profile":"blade","set":{sets}}}"#),
    );
    assert_eq!(status, 200, "{text}");
    let v = json(&text);
    assert_eq!(v["cuttable"], false);
    let f = v["findings"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["finding"]["rule"] == "narrow-feature")
        .expect("the narrow slot is listed")
        .clone();
    assert_eq!(f["finding"]["severity"], "error");
    // Its mark lies on the SVG page.
    let svg = v["svg"].as_str().expect("the sheet is still shown");
    let vb: Vec<f64> = svg
        .split("viewBox=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap()
        .split(' ')
        .map(|x| x.parse().unwrap())
        .collect();
    let (x, y) = (
        f["svg_xy_mm"][0].as_f64().unwrap(),
        f["svg_xy_mm"][1].as_f64().unwrap(),
    );
    assert!(
        x > 0.0 && x < vb[2] && y > 0.0 && y < vb[3],
        "({x}, {y}) off {vb:?}"
    );
    // Downloads refuse as `cutfold build` does, with its message.
    let (code, message) = cli_error(&[
        "build",
        "templates/oscillator.toml",
        "--profile",
        "blade",
        "--set",
        "parts.frame.slot_length_mm=8",
        "--set",
        "parts.frame.slot_width_mm=0.5",
        "-o",
        tempfile::tempdir().unwrap().path().to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert_eq!(
        v["gate"].as_str().unwrap().lines().next(),
        Some(message.as_str())
    );
    let (status, body) = get(
        &url,
        "api/files/oscillator.svg?profile=blade&set=parts.frame.slot_length_mm%3D8&set=parts.frame.slot_width_mm%3D0.5",
    );
    assert_eq!(status, 422);
    let e = json(&String::from_utf8(body).unwrap());
    assert_eq!(
        e["error"].as_str().unwrap().lines().next(),
        Some(message.as_str())
    );
}

#[test]
fn the_template_given_to_serve_comes_first_and_keeps_its_path_in_messages() {
    let text = std::fs::read_to_string("templates/swimmer.toml")
        .unwrap()
        .replace("name = \"swimmer\"", "name = \"my-swimmer\"");
    let src = cutfold::input::Source {
        name: "designs/my-swimmer.toml".into(),
        text,
    };
    let url = start(Options {
        extra: Some(src),
        ..Default::default()
    });
    let (_, body) = get(&url, "api/templates");
    let v = json(&String::from_utf8(body).unwrap());
    assert_eq!(v["templates"][0], "my-swimmer");
    // The default design is the given one.
    let (status, text) = post(&url, "api/predict", "{}");
    assert_eq!(status, 200);
    assert_eq!(json(&text)["design"], "my-swimmer");
    let (status, text) = post(
        &url,
        "api/predict",
        r#"{"set":["parts.osc.frame.span_mm=-3"]}"#,
    );
    assert_eq!(status, 400);
    assert!(
        json(&text)["error"]
            .as_str()
            .unwrap()
            .starts_with("--set parts.osc.frame.span_mm=-3: key `parts.osc.frame.span_mm`"),
        "{text}"
    );
    let (status, _) = get(&url, "api/files/my-swimmer.fold");
    assert_eq!(status, 200);
}

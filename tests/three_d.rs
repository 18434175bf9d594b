//! The folded device in 3-D: OBJ that strict readers load, a glTF binary
//! with both stable states that the Khronos validator passes, the flaps
//! open and closed as each state has them.

mod common;

use cutfold::export;
use std::process::Command;

#[test]
fn obj_has_one_object_per_part_and_no_comments_on_records() {
    for t in common::templates() {
        let b = common::template(&t, &[]);
        let obj = export::obj::to_string(&b);
        let mut objects = Vec::new();
        for (k, line) in obj.lines().enumerate() {
            if k == 0 {
                assert!(line.starts_with("# "), "{t}: header");
                continue;
            }
            assert!(!line.contains('#'), "{t}: comment on a record: {line}");
            let mut words = line.split_whitespace();
            match words.next() {
                Some("o") => {
                    let name = words.next().unwrap();
                    assert!(
                        words.next().is_none(),
                        "{t}: name of more than one token: {line}"
                    );
                    assert!(name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_'));
                    objects.push(name.to_string());
                }
                Some("g") | Some("v") | Some("f") | Some("l") => {}
                other => panic!("{t}: unexpected record {other:?}"),
            }
        }
        // Object names keep to letters, digits and `_`: an included part's
        // `osc.frame` is `osc_frame`.
        let mut parts: Vec<String> = b
            .sheet
            .faces
            .iter()
            .map(|f| f.part.replace('.', "_"))
            .collect();
        parts.sort();
        parts.dedup();
        let mut want = parts.clone();
        for k in 1..=b.folded_report.actuators.len() {
            want.push(format!("actuator_{k}"));
        }
        let mut got = objects.clone();
        got.sort();
        want.sort();
        assert_eq!(got, want, "{t}");
    }
}

#[test]
fn flaps_are_closed_for_the_taut_actuator_and_open_for_the_slack_one() {
    let b = common::reference(&[]);
    let flap_tip_x = |state: usize, part: &str| {
        let f = b.states[state]
            .faces
            .iter()
            .find(|f| f.part == part && f.face == "flap")
            .unwrap();
        f.vertices.iter().map(|v| v.x.abs()).fold(0.0, f64::max)
    };
    let post = 69.0 - b.folded_report.rise_mm.min(2.12);
    // State 1: switch 1 (right) closed on its post, switch 2 open.
    assert!((flap_tip_x(0, "contact_right") - post).abs() < 0.05);
    assert!(flap_tip_x(0, "contact_left") > post + 5.0);
    assert!((flap_tip_x(1, "contact_left") - post).abs() < 0.05);
    assert!(flap_tip_x(1, "contact_right") > post + 5.0);
    // The taut actuator spans its tied length; the slack one is shorter
    // (the beam moved 2h toward it, its open flap took some back).
    let len = |s: usize, k: usize| {
        let (_, a, c) = &b.states[s].actuators[k];
        a.distance(*c)
    };
    assert!((len(0, 0) - 69.0).abs() < 1e-6);
    assert!(len(0, 1) < 69.0 - 0.1, "{}", len(0, 1));
}

#[test]
fn obj_and_glb_load_in_trimesh_when_available() {
    if !common::optional_reader(
        common::python_has("trimesh"),
        "CUTFOLD_REQUIRE_TRIMESH",
        "trimesh",
    ) {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    for t in common::templates() {
        let b = common::template(&t, &[]);
        let obj = dir.path().join("d.obj");
        let glb = dir.path().join("d.glb");
        std::fs::write(&obj, export::obj::to_string(&b)).unwrap();
        std::fs::write(&glb, export::glb::to_bytes(&b).unwrap()).unwrap();
        let faces: usize = b.states[0].faces.iter().map(|f| f.triangles.len()).sum();
        let script = format!(
            "import trimesh\n\
             m = trimesh.load(r'{}', force='mesh')\n\
             assert len(m.faces) == {faces}, len(m.faces)\n\
             s = trimesh.load(r'{}')\n\
             assert len(s.geometry) > 0\n\
             print(len(m.faces), len(s.geometry))",
            obj.display(),
            glb.display()
        );
        let o = Command::new("python3")
            .args(["-c", &script])
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{t}: {}{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        );
    }
}

#[test]
fn glb_passes_the_khronos_validator_when_available() {
    let modules = std::env::var("CUTFOLD_NODE_MODULES").ok();
    let have = modules
        .as_ref()
        .is_some_and(|m| std::path::Path::new(m).join("gltf-validator").exists());
    if !common::optional_reader(have, "CUTFOLD_REQUIRE_FOLDJS", "gltf-validator") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let mut files = Vec::new();
    for t in common::templates() {
        let b = common::template(&t, &[]);
        let p = dir.path().join(format!("{}.glb", b.design.design.name));
        std::fs::write(&p, export::glb::to_bytes(&b).unwrap()).unwrap();
        files.push(p);
    }
    let o = Command::new("node")
        .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/gltf_check.js"))
        .args(&files)
        .env("NODE_PATH", modules.unwrap())
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{out}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(out.matches("\"errors\":0").count(), files.len(), "{out}");
}

/// Assimp (the Open Asset Import Library, as `assimp info`) loads every
/// template's OBJ and glTF: one mesh per part plus the actuator lines.
#[test]
fn assimp_loads_every_obj_and_glb() {
    let have = Command::new("assimp").arg("version").output().is_ok();
    if !common::optional_reader(have, "CUTFOLD_REQUIRE_ASSIMP", "assimp") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    for t in common::templates() {
        let b = common::template(&t, &[]);
        let mut parts: Vec<&str> = b.sheet.faces.iter().map(|f| f.part.as_str()).collect();
        parts.sort_unstable();
        parts.dedup();
        let obj = dir.path().join("d.obj");
        std::fs::write(&obj, export::obj::to_string(&b)).unwrap();
        let o = Command::new("assimp")
            .arg("info")
            .arg(&obj)
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(o.status.success(), "{t}: {text}");
        let meshes = text
            .lines()
            .find_map(|l| l.strip_prefix("Meshes:"))
            .and_then(|n| n.trim().parse::<usize>().ok());
        assert_eq!(
            meshes,
            Some(parts.len() + b.folded_report.actuators.len()),
            "{t}: {text}"
        );
        for p in &parts {
            let name = format!("({})", p.replace('.', "_"));
            assert!(text.contains(&name), "{t}: no mesh {name}");
        }
        let glb = dir.path().join("d.glb");
        std::fs::write(&glb, export::glb::to_bytes(&b).unwrap()).unwrap();
        let o = Command::new("assimp")
            .arg("info")
            .arg(&glb)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{t}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
}

//! OpenSCAD imports cutfold's DXF outlines, arcs and holes exactly: the
//! extruded CUT_OUTER minus CUT_INNER has cutfold's own area within 0.1 %.
//! Needs `openscad` (Debian package; CI installs it).

mod common;
use cutfold::export::curves::Curves;
use cutfold::export::dxf::Version;
use cutfold::geom::Contour;
use cutfold::sheet::Layer;

/// Area of a plan's closed contours on one layer, mm².
fn area_mm2(plan: &cutfold::fab::Plan, layer: Layer) -> f64 {
    plan.items
        .iter()
        .filter(|i| i.layer == layer && i.path.closed)
        .map(|i| {
            Contour {
                vertices: i.path.vertices.clone(),
            }
            .area_mm2()
        })
        .sum()
}

/// Volume of an ASCII STL, mm³ (signed tetrahedra from the origin).
fn stl_volume_mm3(stl: &str) -> f64 {
    let v: Vec<[f64; 3]> = stl
        .lines()
        .filter_map(|l| l.trim().strip_prefix("vertex "))
        .map(|l| {
            let n: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            [n[0], n[1], n[2]]
        })
        .collect();
    v.chunks(3)
        .map(|t| {
            let (a, b, c) = (t[0], t[1], t[2]);
            (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                + a[2] * (b[0] * c[1] - b[1] * c[0]))
                / 6.0
        })
        .sum()
}

/// The part (outline minus holes) when `L` is "", else one layer.
const SCAD: &str = r#"
module cut(layer) import(file = F, layer = layer, $fn = 0, $fa = 0.5, $fs = 0.01);
linear_extrude(height = 1)
    if (L == "") difference() { cut("CUT_OUTER"); cut("CUT_INNER"); }
    else cut(L);
"#;

#[test]
fn openscad_imports_oscillator_and_swimmer_dxf_with_arcs_and_holes() {
    let have = std::process::Command::new("openscad")
        .arg("--version")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if !common::optional_reader(have, "CUTFOLD_REQUIRE_OPENSCAD", "openscad") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let scad = dir.path().join("cut.scad");
    std::fs::write(&scad, SCAD).unwrap();
    let mut report = Vec::new();
    for name in ["oscillator", "swimmer"] {
        let t = format!("{}/templates/{name}.toml", env!("CARGO_MANIFEST_DIR"));
        let built = common::template(&t, &[]);
        let plan = cutfold::fab::plan(&built.sheet, &cutfold::fab::Profile::default()).unwrap();
        let outer = area_mm2(&plan, Layer::CutOuter);
        let inner = area_mm2(&plan, Layer::CutInner);
        for (version, curves) in [
            (Version::R12, Curves::default_for(Version::R12)),
            (Version::R2000, Curves::Arcs),
            (
                Version::R12,
                Curves::Lines {
                    tolerance_mm: 0.002,
                },
            ),
            (
                Version::R2000,
                Curves::Lines {
                    tolerance_mm: 0.002,
                },
            ),
        ] {
            let bytes =
                cutfold::export::dxf::plan_to_bytes_with(&built, &plan, version, curves).unwrap();
            let dxf = dir.path().join(format!("{name}.dxf"));
            std::fs::write(&dxf, bytes).unwrap();
            // The holes alone, the outline alone, and the part.
            for (layer, want) in [
                ("CUT_INNER", inner),
                ("CUT_OUTER", outer),
                ("", outer - inner),
            ] {
                let stl = dir.path().join(format!("{name}.stl"));
                let out = std::process::Command::new("openscad")
                    .arg("-o")
                    .arg(&stl)
                    .arg("-D")
                    .arg(format!("F=\"{}\"", dxf.display()))
                    .arg("-D")
                    .arg(format!("L=\"{layer}\""))
                    .arg(&scad)
                    .output()
                    .unwrap();
                let log = String::from_utf8_lossy(&out.stderr).to_string();
                let what = format!("{name} {version:?} {curves:?} {layer:?}");
                assert!(out.status.success(), "{what}: {log}");
                assert!(
                    !log.contains("WARNING") && !log.contains("ERROR"),
                    "{what}: {log}"
                );
                let got = stl_volume_mm3(&std::fs::read_to_string(&stl).unwrap());
                let err = (got - want).abs() / want;
                report.push(format!(
                    "{what}: OpenSCAD {got:.2} mm², cutfold {want:.2} mm², {:.4} %",
                    err * 100.0
                ));
                // Chords lose about (4/3) tol / r of a hole's area: 0.3 %
                // for the 1 mm tie holes at 0.002 mm.
                let limit = match (curves, layer) {
                    (Curves::Lines { .. }, "CUT_INNER") => 0.005,
                    _ => 0.001,
                };
                assert!(err < limit, "{}", report.join("\n"));
            }
        }
    }
    eprintln!("{}", report.join("\n"));
}

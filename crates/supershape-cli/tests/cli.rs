//! End-to-end tests of the `supershape` binary.

use std::path::PathBuf;
use std::process::{Command, Output};

fn supershape(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_supershape"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn json(args: &[&str]) -> serde_json::Value {
    let o = supershape(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).expect("valid JSON")
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("supershape-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn mesh_writes_every_format_and_reads_back_closed() {
    for ext in ["obj", "stl", "ply", "glb"] {
        let path = temp(&format!("shape.{ext}"));
        let p = path.to_str().unwrap();
        let v = json(&[
            "mesh",
            "superellipsoid",
            "--eps1",
            "0.5",
            "--eps2",
            "1.5",
            "--scale",
            "1,2,3",
            "--resolution",
            "64",
            "-o",
            p,
            "--json",
        ]);
        assert_eq!(v["closed_manifold"], true);
        let format = supershape_io::MeshFormat::from_path(&path, false).unwrap();
        let mut f = std::io::BufReader::new(std::fs::File::open(&path).unwrap());
        let mesh = supershape_io::read_mesh(&mut f, format).unwrap();
        assert!(mesh.is_closed_manifold(), "{ext}");
        assert_eq!(
            mesh.triangles.len() as u64,
            v["triangles"].as_u64().unwrap()
        );
    }
}

#[test]
fn measure_json_has_the_contract_keys() {
    let v = json(&[
        "measure",
        "superellipsoid",
        "--eps1",
        "1",
        "--eps2",
        "1",
        "--scale",
        "1,2,3",
        "--json",
    ]);
    assert!((v["volume"].as_f64().unwrap() - 8.0 * std::f64::consts::PI).abs() < 1e-12);
    assert!((v["surface_area"].as_f64().unwrap() - 48.88214630258206).abs() < 1e-8);
    let inertia = v["inertia"].as_array().unwrap();
    assert_eq!(inertia.len(), 3);
    // ellipsoid: I_xx = V (b² + c²)/5
    assert!(
        (inertia[0][0].as_f64().unwrap() - 8.0 * std::f64::consts::PI * 13.0 / 5.0).abs() < 1e-11
    );
    let v = json(&[
        "measure",
        "superformula",
        "--m",
        "4",
        "--n1",
        "2",
        "--n2",
        "2",
        "--n3",
        "2",
        "--a",
        "2",
        "--json",
    ]);
    assert!((v["perimeter"].as_f64().unwrap() - 9.688448220547676).abs() < 1e-9);
    for key in ["area", "Ix", "Iy", "J", "compactness"] {
        assert!(v[key].is_number(), "{key}");
    }
    let v = json(&["measure", "superellipse", "--n", "2", "--json"]);
    assert!((v["pi_n"].as_f64().unwrap() - std::f64::consts::PI).abs() < 1e-14);
    for kind in [
        &["supertoroid"][..],
        &["supershape3d", "--torus", "3"],
        &["sweep", "--line", "2"],
    ] {
        let mut args = vec!["measure"];
        args.extend_from_slice(kind);
        args.push("--json");
        assert!(json(&args)["volume"].as_f64().unwrap() > 0.0, "{kind:?}");
    }
}

#[test]
fn constants() {
    let v = json(&["pi-n", "--solve", "pi", "--json"]);
    assert!((v["n"].as_f64().unwrap() - 0.561494).abs() < 1e-6);
    let v = json(&["pi-n", "1", "--json"]);
    assert!((v["pi_n"].as_f64().unwrap() - 2.0 * 2f64.sqrt()).abs() < 1e-14);
    let v = json(&["compactness", "--maximize", "--json"]);
    assert!((v["n"].as_f64().unwrap() - 4.394).abs() < 1e-3);
}

#[test]
fn curves_write_svg_and_csv() {
    let svg = temp("c.svg");
    let v = json(&[
        "curve",
        "superformula",
        "--m",
        "7/6",
        "--n1",
        "0.3",
        "--n2",
        "0.3",
        "--n3",
        "0.3",
        "-o",
        svg.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["closed"], true);
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<path"));
    let csv = temp("c.csv");
    let o = supershape(&[
        "curve",
        "superellipse",
        "--n",
        "4",
        "--points",
        "100",
        "-o",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    assert_eq!(std::fs::read_to_string(&csv).unwrap().lines().count(), 101);
}

#[test]
fn bad_input_fails_with_one_readable_line() {
    let out = temp("x.glb");
    let o = out.to_str().unwrap();
    for args in [
        &["mesh", "superellipsoid", "--eps1", "-1", "-o", o][..],
        &["mesh", "superellipsoid", "--scale", "1,2", "-o", o],
        &["mesh", "superellipsoid", "--eps1", "NaN", "-o", o],
        &["mesh", "superellipsoid", "-o", "x.fbx"],
        &["mesh", "superellipsoid"],
        &["mesh", "supertoroid", "--a4", "0.5", "-o", o],
        &["mesh", "supershape3d", "--r1", "7/6,1,1,1", "-o", o],
        &["measure", "superformula", "--m", "3.14159265358979"],
        &["measure", "superformula", "--m", "abc"],
        &["curve", "superformula", "-o", "x.png"],
        &["pi-n", "-2"],
        &["mesh", "superellipsoid", "--resolution", "3", "-o", o],
    ] {
        let r = supershape(args);
        assert!(!r.status.success(), "{args:?} should fail");
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(
            err.trim().lines().count() == 1 || err.contains("Usage"),
            "{args:?}: {err}"
        );
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn every_command_has_help_with_an_example() {
    for cmd in ["mesh", "curve", "measure", "pi-n", "compactness", "demo"] {
        let o = supershape(&[cmd, "--help"]);
        assert!(o.status.success());
        assert!(stdout(&o).contains("Example"), "{cmd}");
    }
}

#[test]
fn demo_writes_the_gallery() {
    let dir = temp("demo");
    let v = json(&[
        "demo",
        "--out",
        dir.to_str().unwrap(),
        "--resolution",
        "48",
        "--json",
    ]);
    let solids = v["solids"].as_array().unwrap();
    assert!(solids.len() >= 8);
    for s in solids {
        assert_eq!(s["closed_manifold"], true, "{s}");
        assert!(s["relative_difference"].as_f64().unwrap() < 0.05, "{s}");
        assert!(dir.join(s["file"].as_str().unwrap()).exists());
    }
    for kind in ["superellipsoid", "supertoroid", "supershape3d", "sweep"] {
        assert!(solids.iter().any(|s| s["kind"] == kind), "{kind}");
    }
    assert!(v["curves"]
        .as_array()
        .unwrap()
        .iter()
        .any(|c| c["file"].as_str().unwrap().contains("rational")));
}

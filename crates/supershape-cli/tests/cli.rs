//! End-to-end tests of the `supershape` binary.

use std::path::Path;

mod util;

use util::{fails_in_one_line, json, stdout, supershape, temp};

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
        assert_eq!(mesh.triangles.len() as u64, v["triangles"].as_u64().unwrap());
    }
}

#[test]
fn measure_json_has_the_contract_keys() {
    let v = json(&["measure", "superellipsoid", "--eps1", "1", "--eps2", "1", "--scale", "1,2,3", "--json"]);
    assert!((v["volume"].as_f64().unwrap() - 8.0 * std::f64::consts::PI).abs() < 1e-12);
    assert!((v["surface_area"].as_f64().unwrap() - 48.88214630258206).abs() < 1e-8);
    let inertia = v["inertia"].as_array().unwrap();
    assert_eq!(inertia.len(), 3);
    // ellipsoid: I_xx = V (b² + c²)/5
    assert!((inertia[0][0].as_f64().unwrap() - 8.0 * std::f64::consts::PI * 13.0 / 5.0).abs() < 1e-11);
    let v = json(&["measure", "superformula", "--m", "4", "--n1", "2", "--n2", "2", "--n3", "2", "--a", "2", "--json"]);
    assert!((v["perimeter"].as_f64().unwrap() - 9.688448220547676).abs() < 1e-9);
    for key in ["area", "Ix", "Iy", "J", "compactness"] {
        assert!(v[key].is_number(), "{key}");
    }
    let v = json(&["measure", "superellipse", "--n", "2", "--json"]);
    assert!((v["pi_n"].as_f64().unwrap() - std::f64::consts::PI).abs() < 1e-14);
    for kind in [&["supertoroid"][..], &["supershape3d", "--torus", "3"], &["sweep", "--length", "2"]] {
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
    let v =
        json(&["curve", "superformula", "--m", "7/6", "--n1", "0.3", "--n2", "0.3", "--n3", "0.3", "-o", svg.to_str().unwrap(), "--json"]);
    assert_eq!(v["closed"], true);
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<path"));
    let csv = temp("c.csv");
    let o = supershape(&["curve", "superellipse", "--n", "4", "--points", "100", "-o", csv.to_str().unwrap()]);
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
        assert!(err.trim().lines().count() == 1 || err.contains("Usage"), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn every_command_has_help_with_an_example() {
    for cmd in [
        "mesh",
        "curve",
        "measure",
        "pi-n",
        "compactness",
        "demo",
        "fit",
        "sample",
        "synth",
        "eval",
        "csg",
        "code",
        "abstract",
        "eval-abstraction",
    ] {
        let o = supershape(&[cmd, "--help"]);
        assert!(o.status.success());
        assert!(stdout(&o).contains("Example"), "{cmd}");
    }
}

#[test]
fn demo_writes_the_gallery() {
    let dir = temp("demo");
    let v = json(&["demo", "--out", dir.to_str().unwrap(), "--resolution", "48", "--json"]);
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
    assert!(v["curves"].as_array().unwrap().iter().any(|c| c["file"].as_str().unwrap().contains("rational")));
    let m = &v["modeling"];
    assert_eq!(m["closed_manifold"], true);
    assert!(m["primitives"].as_u64().unwrap() >= 5);
    // mesher and Monte Carlo on the field agree within 4σ + the meshing error
    let (mesh, mc, sigma) =
        (m["mesh_volume"].as_f64().unwrap(), m["monte_carlo_volume"].as_f64().unwrap(), m["monte_carlo_sigma"].as_f64().unwrap());
    assert!((mesh - mc).abs() < 4.0 * sigma + 0.01 * mesh, "{m}");
    assert!(dir.join("bracket.glb").exists());
    let a = &v["abstraction"];
    assert!(a["iou"].as_f64().unwrap() > 0.85, "{a}");
    assert_eq!(a["truth"].as_array().unwrap().len(), 5);
    assert!(dir.join("table_parts.glb").exists() && dir.join("table_cloud.ply").exists());
}

fn scene_path(name: &str) -> String {
    format!("{}/../../examples/scenes/{name}.json", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn every_example_scene_meshes_to_a_closed_solid() {
    for name in ["bracket", "gear", "vase", "ten-parts", "mug"] {
        let out = temp(&format!("{name}.glb"));
        let v = json(&["csg", &scene_path(name), "-o", out.to_str().unwrap(), "--resolution", "96", "--json"]);
        assert_eq!(v["closed_manifold"], true, "{name}: {v}");
        assert!(v["volume"].as_f64().unwrap() > 0.0);
        // the scene's code meshes to the same solid
        let code = v["code"].as_str().unwrap().to_string();
        assert!(code.starts_with("cs-"));
        let again = json(&["csg", "--code", &code, "-o", out.to_str().unwrap(), "--resolution", "96", "--json"]);
        assert_eq!(again["triangles"], v["triangles"], "{name}");
        // rotations come back through their Euler angles: equal to rounding
        assert!((again["volume"].as_f64().unwrap() / v["volume"].as_f64().unwrap() - 1.0).abs() < 1e-12, "{name}");
    }
}

#[test]
fn toml_scenes_read_like_json() {
    let text = std::fs::read_to_string(scene_path("bracket")).unwrap();
    let scene: serde_json::Value = serde_json::from_str(&text).unwrap();
    let toml_path = temp("bracket.toml");
    std::fs::write(&toml_path, toml::to_string(&scene).unwrap()).unwrap();
    let out = temp("bracket-toml.glb");
    let a = json(&["csg", &scene_path("bracket"), "-o", out.to_str().unwrap(), "--resolution", "64", "--json"]);
    let b = json(&["csg", toml_path.to_str().unwrap(), "-o", out.to_str().unwrap(), "--resolution", "64", "--json"]);
    assert_eq!(a["volume"], b["volume"]);
    assert_eq!(a["code"], b["code"]);
}

#[test]
fn codes_stand_in_for_parameters() {
    let code = json(&["code", "encode", "superellipsoid", "--eps1", "0.5", "--eps2", "1.5", "--scale", "1,2,3", "--json"]);
    assert_eq!(code["precision"], "compact");
    assert!(code["bytes"].as_u64().unwrap() <= 40);
    let code = code["code"].as_str().unwrap().to_string();
    let by_code = json(&["measure", "--code", &code, "--json"]);
    let by_params = json(&["measure", "superellipsoid", "--eps1", "0.5", "--eps2", "1.5", "--scale", "1,2,3", "--json"]);
    assert_eq!(by_code["volume"], by_params["volume"]);
    let decoded = json(&["code", "decode", &code, "--json"]);
    assert_eq!(decoded["shape"]["eps2"], 1.5);
    assert_eq!(decoded["shape"]["scale"], serde_json::json!([1.0, 2.0, 3.0]));
    let out = temp("from-code.stl");
    assert_eq!(json(&["mesh", "--code", &code, "-o", out.to_str().unwrap(), "--json"])["closed_manifold"], true);
    let flower = json(&["code", "encode", "superformula", "--m", "7/6", "--n1", "0.3", "--n2", "0.3", "--n3", "0.3", "--json"]);
    assert!(flower["bytes"].as_u64().unwrap() <= 20);
    let svg = temp("from-code.svg");
    assert!(supershape(&["curve", "--code", flower["code"].as_str().unwrap(), "-o", svg.to_str().unwrap()]).status.success());
    // wrong kind for the command, corrupt codes, both or neither: one line, non-zero
    let mut corrupt = code.clone();
    corrupt.replace_range(5..6, if &code[5..6] == "A" { "B" } else { "A" });
    for args in [
        vec!["mesh", "--code", flower["code"].as_str().unwrap(), "-o", out.to_str().unwrap()],
        vec!["mesh", "--code", &corrupt, "-o", out.to_str().unwrap()],
        vec!["mesh", "--code", "sq-", "-o", out.to_str().unwrap()],
        vec!["mesh", "-o", out.to_str().unwrap()],
        vec!["code", "decode", "hello"],
        vec!["csg", "--code", &code[..code.len() - 3], "-o", out.to_str().unwrap()],
    ] {
        let o = supershape(&args);
        assert!(!o.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
    }
}

#[test]
fn bad_scenes_fail_cleanly() {
    let out = temp("bad.glb");
    for (text, expect) in [
        (r#"{"root": {"op": "unoin", "children": []}}"#, "unknown variant"),
        (r#"{"root": {"op": "shape", "kind": "superellipsoid", "eps1": 0.5}}"#, "eps2"),
        (r#"{"root": {"op": "shape", "kind": "superellipsoid", "eps1": 0.5, "eps2": 1, "n1": 3}}"#, "not a parameter"),
        (r#"{"root": {"op": "shape", "kind": "superformula", "m": 5, "n1": 1, "n2": 1, "n3": 1}}"#, "extrude"),
        (r#"{"root": {"op": "union", "children": []}}"#, "at least one"),
        (r#"{"root": {"op": "complement", "children": [{"op": "shape", "kind": "superellipsoid", "eps1": 1, "eps2": 1}]}}"#, "unbounded"),
        (r#"{"root": {"op": "shape", "kind": "superellipsoid", "eps1": 1, "eps2": 1, "rotation": [[1,0,0],[0,2,0],[0,0,1]]}}"#, "rotation"),
        (
            r#"{"root": {"op": "difference", "children": [{"op": "shape", "kind": "superellipsoid", "eps1": 1, "eps2": 1}, {"op": "shape", "kind": "superellipsoid", "eps1": 1, "eps2": 1, "scale": [2, 2, 2]}]}}"#,
            "empty",
        ),
        ("{", "not a valid scene"),
    ] {
        let path = temp("bad.json");
        std::fs::write(&path, text).unwrap();
        let o = supershape(&["csg", path.to_str().unwrap(), "-o", out.to_str().unwrap()]);
        assert!(!o.status.success(), "{text}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(expect), "{text}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
}

#[test]
fn synth_fit_and_eval_round_trip() {
    let dir = temp("synth");
    let o = supershape(&["synth", "--set", "clean,outlier20", "--count", "3", "--points", "400", "--out", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let cloud = dir.join("outlier20_000.ply");
    let glb = temp("fitted.glb");
    let v = json(&["fit", cloud.to_str().unwrap(), "--json", "-o", glb.to_str().unwrap()]);
    // the fit document (ARCHITECTURE.md §5)
    let s = &v["superquadrics"][0];
    for key in ["eps1", "eps2", "scale", "rotation", "translation", "inlier_ratio", "residual"] {
        assert!(!s[key].is_null(), "{key}");
    }
    assert_eq!(v["method"], "ems");
    assert_eq!(v["points"], 500);
    assert!(v["seconds"].is_number());
    assert!((s["inlier_ratio"].as_f64().unwrap() - 0.8).abs() < 0.03);
    assert!(glb.exists());
    // the ground truth parses as a fit document too, and the fit is close to it
    let truth: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("outlier20_000.json")).unwrap()).unwrap();
    let t = serde_json::from_value::<supershape_io::FitDocument>(truth.clone()).unwrap().superellipsoids().unwrap();
    let f = serde_json::from_value::<supershape_io::FitDocument>(v.clone()).unwrap().superellipsoids().unwrap();
    assert!(supershape::fit::metrics::volumetric_iou(&t[0], &f[0], 20_000, 1) > 0.95);
    // a folder, in parallel
    let all = json(&["fit", dir.to_str().unwrap(), "--json"]);
    assert_eq!(all["fits"].as_array().unwrap().len(), 6);
    // eval
    let e = json(&["eval", dir.to_str().unwrap(), "--json"]);
    let sets = e["sets"].as_array().unwrap();
    assert_eq!(sets.len(), 2);
    for s in sets {
        assert_eq!(s["iou_above_0.9"], 3, "{s}");
        assert!(s["median_chamfer_over_mean_axis"].as_f64().unwrap() < 0.005);
    }
    for method in ["radial", "lsq"] {
        let v = json(&["fit", dir.join("clean_001.ply").to_str().unwrap(), "--method", method, "--json"]);
        assert_eq!(v["method"], method);
    }
}

#[test]
fn sample_writes_points_on_the_surface() {
    let out = temp("s.xyz");
    let o = supershape(&[
        "sample",
        "superellipsoid",
        "--eps1",
        "0.3",
        "--eps2",
        "1",
        "--scale",
        "1,2,3",
        "--spacing",
        "0.1",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let pts = supershape_io::read_points(&out, supershape_io::MeshPoints::Vertices).unwrap();
    let s = supershape::Superellipsoid::new(0.3, 1.0, [1.0, 2.0, 3.0]).unwrap();
    assert!(pts.len() > 1000);
    assert!(pts.iter().all(|p| (s.inside_outside(p) - 1.0).abs() < 1e-12));
    assert!(!supershape(&["sample", "superellipsoid", "-o", out.to_str().unwrap()]).status.success());
}

#[test]
fn bad_clouds_fail_cleanly() {
    let cases: [(&str, &[u8]); 5] = [
        ("empty.xyz", b""),
        ("nan.xyz", b"nan nan nan\nnan 1 2\n"),
        ("few.xyz", b"0 0 0\n1 0 0\n0 1 0\n"),
        ("line.xyz", b"0 0 0\n1 1 1\n2 2 2\n3 3 3\n4 4 4\n5 5 5\n6 6 6\n7 7 7\n8 8 8\n9 9 9\n10 10 10\n11 11 11\n"),
        ("garbage.ply", b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n2\n"),
    ];
    for (name, bytes) in cases {
        let path = temp(name);
        std::fs::write(&path, bytes).unwrap();
        let o = supershape(&["fit", path.to_str().unwrap()]);
        assert!(!o.status.success(), "{name}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.trim().lines().count(), 1, "{name}: {err}");
        assert!(!err.contains("panicked"));
    }
}

#[test]
fn synth_multi_writes_parts_and_labels() {
    let dir = temp("multi");
    let o = supershape(&["synth", "--multi", "--count", "2", "--points", "400", "--out", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let truth: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("multi_001.json")).unwrap()).unwrap();
    let parts = truth["superquadrics"].as_array().unwrap();
    assert!((2..=8).contains(&parts.len()));
    assert_eq!(truth["labels"].as_array().unwrap().len(), 400);
    assert!(dir.join("multi_001.ply").exists());
    assert!(!supershape(&["synth", "--multi", "--set", "clean", "--out", dir.to_str().unwrap()]).status.success());
}

#[test]
fn a_hollow_object_is_abstracted_as_parts_less_a_subtracted_one() {
    // The mug scene meshed, its surface abstracted as points: body and handle, less the hollow.
    let mesh = temp("mug.stl");
    json(&["csg", &scene_path("mug"), "-o", mesh.to_str().unwrap(), "--resolution", "96", "--json"]);
    let carved = temp("mug_parts.ply");
    let doc = json(&["abstract", mesh.to_str().unwrap(), "--method", "hierarchical", "--json", "-o", carved.to_str().unwrap()]);
    let subtracted = doc["subtracted"].as_array().expect("a subtracted part");
    assert!(!subtracted.is_empty() && doc["superquadrics"].as_array().unwrap().len() <= 4, "{doc}");
    let parts = temp("mug_parts.json");
    std::fs::write(&parts, serde_json::to_string(&doc).unwrap()).unwrap();
    let eval = json(&["eval-abstraction", mesh.to_str().unwrap(), parts.to_str().unwrap(), "--json"]);
    assert!(eval["chamfer_l1_over_diagonal"].as_f64().unwrap() < 0.01 && eval["iou"].as_f64().unwrap() > 0.85, "{eval}");
    // The written solid is the carved one: closed, with the volume of a hollow mug.
    let read = |path: &std::path::Path| match supershape_io::read_surface(path).unwrap() {
        supershape_io::Surface::Mesh(mesh) => mesh,
        supershape_io::Surface::Points(_) => panic!("{} is not a mesh", path.display()),
    };
    let (written, solid) = (read(&carved), read(&mesh));
    assert!(written.is_closed_manifold());
    assert!((written.volume() / solid.volume() - 1.0).abs() < 0.15, "{} vs {}", written.volume(), solid.volume());
    let text = String::from_utf8(supershape(&["abstract", mesh.to_str().unwrap(), "--method", "hierarchical"]).stdout).unwrap();
    assert!(text.contains("subtracted"), "{text}");
}

#[test]
fn abstract_writes_parts_and_eval_measures_them() {
    let dir = temp("abstract");
    let o = supershape(&["synth", "--multi", "--count", "3", "--points", "2000", "--out", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let cloud = dir.join("multi_002.ply");
    let glb = dir.join("parts.glb");
    let doc = json(&["abstract", cloud.to_str().unwrap(), "--json", "--labels", "-o", glb.to_str().unwrap()]);
    let parts = doc["superquadrics"].as_array().unwrap();
    assert!(!parts.is_empty() && parts.len() <= 20);
    for key in ["eps1", "eps2", "scale", "rotation", "translation", "inlier_ratio", "residual"] {
        assert!(parts[0].get(key).is_some(), "{key}");
    }
    assert_eq!(doc["labels"].as_array().unwrap().len(), 2000);
    assert_eq!(doc["method"], "hierarchical");
    let glb_bytes = std::fs::read(&glb).unwrap();
    assert_eq!(&glb_bytes[..4], b"glTF");
    let parts_path = dir.join("parts.json");
    std::fs::write(&parts_path, serde_json::to_string(&doc).unwrap()).unwrap();
    let truth = dir.join("multi_002.json");
    let eval =
        json(&["eval-abstraction", cloud.to_str().unwrap(), parts_path.to_str().unwrap(), "--truth", truth.to_str().unwrap(), "--json"]);
    assert!(eval["chamfer_l1_over_diagonal"].as_f64().unwrap() < 0.03, "{eval}");
    assert!(eval["iou"].as_f64().unwrap() > 0.7, "{eval}");
    // A merged STL of the parts, and a closed mesh abstracted by marching primitives.
    let stl = dir.join("parts.stl");
    assert!(supershape(&["abstract", cloud.to_str().unwrap(), "-o", stl.to_str().unwrap()]).status.success());
    let marched = json(&["abstract", stl.to_str().unwrap(), "--method", "hierarchical", "--max-primitives", "4", "--json"]);
    assert!(marched["superquadrics"].as_array().unwrap().len() <= 4);
    // Bad input: one readable line, non-zero exit.
    for args in [
        vec!["abstract", "/nonexistent.ply"],
        vec!["abstract", cloud.to_str().unwrap(), "--max-primitives", "0"],
        vec!["abstract", cloud.to_str().unwrap(), "--method", "marching"],
        vec!["eval-abstraction", cloud.to_str().unwrap(), truth.to_str().unwrap(), "--truth", "/nonexistent.json"],
    ] {
        let o = supershape(&args);
        assert!(!o.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.starts_with("error: ") && err.trim_end().lines().count() == 1, "{args:?}: {err}");
    }
}

/// The options of each kind's command, from a shape description (`code decode --json`).
fn options_of(shape: &serde_json::Value) -> Vec<String> {
    let mut args = vec![shape["kind"].as_str().unwrap().to_string()];
    for (key, value) in shape.as_object().unwrap().iter().filter(|(k, _)| *k != "kind") {
        args.push(format!("--{}", key.replace('_', "-")));
        let list = |v: &serde_json::Value| v.as_array().unwrap().iter().map(|x| x.to_string()).collect::<Vec<_>>().join(",");
        args.push(match value {
            serde_json::Value::String(s) => s.clone(),
            serde_json::Value::Array(_) => list(value),
            serde_json::Value::Object(f) => {
                assert!(
                    f.keys().all(|k| ["m", "n1", "n2", "n3", "a", "b"].contains(&k.as_str())),
                    "a factor beyond the list form: {value}"
                );
                let get = |k: &str, or: &str| f.get(k).map_or(or.to_string(), |v| v.as_str().map_or(v.to_string(), str::to_string));
                format!("{},{},{},{},{},{}", get("m", "?"), get("n1", "?"), get("n2", "?"), get("n3", "?"), get("a", "1"), get("b", "1"))
            }
            other => other.to_string(),
        });
    }
    args
}

#[test]
fn code_decode_round_trips_every_kind() {
    let shapes: [&[&str]; 7] = [
        &["superellipse", "--a", "2", "--n", "3.5", "--ny", "1.25"],
        &["superformula", "--m", "5", "--m2", "3", "--n1", "1", "--n2", "0.3", "--n3", "0.3", "--alpha", "0.5", "--beta", "-0.25"],
        &["superformula", "--m", "7/6", "--n1", "0.3", "--n2", "0.3", "--n3", "0.3", "--rhodonea", "3/2", "--turns", "12"],
        &[
            "superformula",
            "--m",
            "5",
            "--n1",
            "2",
            "--n2",
            "7",
            "--n3",
            "7",
            "--modulation",
            "logarithmic",
            "--growth",
            "-0.3",
            "--turns",
            "3",
        ],
        &["superellipsoid", "--eps1", "0.1", "--eps2", "1.9", "--scale", "1,2,3", "--translate", "1,-2,0.5", "--euler-zyx", "90,0,45"],
        &["supertoroid", "--eps1", "0.5", "--eps2", "1", "--a4", "3", "--euler-zyx-deg", "30,20,10"],
        &["supershape3d", "--r1", "6,1,7,8,1.5,1", "--r2", "4,12,15,15", "--torus", "3", "--translation", "0,0,2"],
    ];
    for args in shapes {
        let code = json(&[&["code", "encode"], args, &["--json"]].concat())["code"].as_str().unwrap().to_string();
        let decoded = json(&["code", "decode", &code, "--json"]);
        let shape = &decoded["shape"];
        assert_eq!(shape["kind"], args[0], "{code}");
        // The description's names are the command's options: encoding them again gives the same code.
        let again: Vec<String> =
            ["code", "encode"].iter().map(|s| s.to_string()).chain(options_of(shape)).chain(["--json".to_string()]).collect();
        let again: Vec<&str> = again.iter().map(String::as_str).collect();
        assert_eq!(json(&again)["code"], code.as_str(), "{args:?} → {shape} → {again:?}");
    }
    // The report that opened the issue: m2 and alpha survive.
    let decoded = json(&["code", "decode", "sf-BFAFAQMB6AMsASwB9AEAADI", "--json"]);
    assert_eq!(decoded["shape"]["m2"], "3");
    assert_eq!(decoded["shape"]["alpha"], 0.5);
}

#[test]
fn query_measures_distance_and_contact_from_codes_and_files() {
    // A superellipsoid and a unit sphere 4 along x: the gap is 4 − 1 − 1 = 2.
    let a = "sq-CAD0AdwF6APQB7gLLA";
    let b = "sq-CAHoA-gD6APoA-gDoA8AAAAAFA";
    let v = json(&["query", "distance", a, b, "--json"]);
    assert!((v["distance"].as_f64().unwrap() - 2.0).abs() < 1e-12, "{v}");
    assert_eq!(v["intersecting"], false);
    // The same sphere from a fit document and from a shape description, overlapping A.
    let doc = temp("sphere_fit.json");
    std::fs::write(&doc, r#"{"superquadrics": [{"eps1": 1, "eps2": 1, "scale": [1, 1, 1], "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "translation": [1.5, 0, 0]}]}"#).unwrap();
    let spec = temp("sphere_spec.json");
    std::fs::write(&spec, r#"{"kind": "superellipsoid", "eps1": 1, "eps2": 1, "translation": [1.5, 0, 0]}"#).unwrap();
    for file in [&doc, &spec] {
        let v = json(&["query", "contact", a, file.to_str().unwrap(), "--json"]);
        assert_eq!(v["intersecting"], true, "{v}");
        assert!((v["penetration_depth"].as_f64().unwrap() - 0.5).abs() < 1e-9, "{v}");
    }
    assert_eq!(json(&["query", "intersect", a, doc.to_str().unwrap(), "--json"])["intersecting"], true);
    // A body of parts: the parts of a synthetic multi-part object against a small sphere above it.
    let dir = temp("query_multi");
    assert!(supershape(&["synth", "--multi", "--count", "1", "--out", dir.to_str().unwrap()]).status.success());
    let parts = dir.join("multi_000.json");
    let probe =
        stdout(&supershape(&["code", "encode", "superellipsoid", "--scale", "0.2,0.2,0.2", "--translate", "0,0,6"])).trim().to_string();
    let v = json(&["query", "distance", parts.to_str().unwrap(), &probe, "--json"]);
    assert!(v["distance"].as_f64().unwrap() > 0.0 && v["part_a"].is_u64() && v["pairs_queried"].as_u64().unwrap() >= 1, "{v}");
    // A non-convex superellipsoid goes through meshes and says how accurate that is.
    let pinched = stdout(&supershape(&["code", "encode", "superellipsoid", "--eps1", "3", "--translate", "0,0,6"])).trim().to_string();
    let v = json(&["query", "distance", a, &pinched, "--json"]);
    assert!(v["distance"].as_f64().unwrap() > 0.0 && v["accuracy"].as_f64().unwrap() < 1e-2 && v["through"] == "meshes", "{v}");
    // Other solid kinds and CSG scenes too: a supertoroid reaching x = 3 and a union of two unit
    // spheres (at the origin and at x = 3), each against a ball of radius 0.3 / 0.5.
    let torus = stdout(&supershape(&["code", "encode", "supertoroid"])).trim().to_string();
    let ball =
        stdout(&supershape(&["code", "encode", "superellipsoid", "--scale", "0.3,0.3,0.3", "--translate", "5,0,0"])).trim().to_string();
    let v = json(&["query", "distance", &torus, &ball, "--json"]);
    let (d, accuracy) = (v["distance"].as_f64().unwrap(), v["accuracy"].as_f64().unwrap());
    assert!((d - 1.7).abs() <= accuracy && accuracy < 1e-2, "{v}");
    let scene = temp("two_balls.json");
    std::fs::write(
        &scene,
        r#"{"root": {"op": "union", "children": [
        {"op": "shape", "kind": "superellipsoid", "eps1": 1, "eps2": 1},
        {"op": "shape", "kind": "superellipsoid", "eps1": 1, "eps2": 1, "translation": [3, 0, 0]}]}}"#,
    )
    .unwrap();
    let above =
        stdout(&supershape(&["code", "encode", "superellipsoid", "--scale", "0.5,0.5,0.5", "--translate", "3,0,3"])).trim().to_string();
    let v = json(&["query", "distance", scene.to_str().unwrap(), &above, "--json", "--resolution", "120"]);
    let (d, accuracy) = (v["distance"].as_f64().unwrap(), v["accuracy"].as_f64().unwrap());
    assert!((d - 1.5).abs() <= accuracy && accuracy < 2e-2, "{v}");
    // Bad input: one line, non-zero exit.
    let curve = stdout(&supershape(&["code", "encode", "superellipse"])).trim().to_string();
    for args in [
        vec!["query", "distance", parts.to_str().unwrap(), &pinched],
        vec!["query", "distance", a, "nonsense"],
        vec!["query", "distance", a, &curve],
        vec!["query", "distance", a, &torus, "--resolution", "3"],
    ] {
        fails_in_one_line(&args);
    }
}

#[test]
fn minkowski_meshes_sums_and_configuration_obstacles() {
    let (a, b) = ("sq-CAD0AdwF6APQB7gLLA", "sq-CAHoA-gD6APoA-gDoA8AAAAAFA");
    for extra in [vec![], vec!["--cspace"]] {
        let out = temp("sum.stl");
        let args: Vec<&str> =
            ["minkowski", a, b, "-o", out.to_str().unwrap(), "--resolution", "48", "--json"].into_iter().chain(extra).collect();
        let v = json(&args);
        assert_eq!(v["closed_manifold"], true, "{v}");
        // A ⊕ unit ball holds A (volume 4.6 for these axes) and more.
        assert!(v["volume"].as_f64().unwrap() > 20.0, "{v}");
    }
}

#[test]
fn optimize_finds_known_optima_and_rejects_ill_posed_problems() {
    let v = json(&["optimize", "superellipse", "--vary", "n=0.5..20", "--maximize", "compactness", "--json"]);
    let n = v["parameters"]["n"].as_f64().unwrap();
    assert!((n - 4.393656979).abs() < 1e-8, "{v}");
    assert!(v["code"].as_str().unwrap().starts_with("se-") && v["evaluations"].as_u64().unwrap() > 10, "{v}");
    // A circle of perimeter 2π has area π: maximise area at that perimeter over the exponents.
    let v = json(&[
        "optimize",
        "superformula",
        "--m",
        "4",
        "--vary",
        "n1=0.5..8,n2=0.5..8,n3=0.5..8",
        "--maximize",
        "area",
        "--subject-to",
        "perimeter=6.283185307179586",
        "--starts",
        "2",
        "--json",
    ]);
    assert!((v["objective"]["value"].as_f64().unwrap() - std::f64::consts::PI).abs() < 1e-6, "{v}");
    for args in [
        vec!["optimize", "superellipse", "--vary", "n=1..3", "--maximize", "volume"],
        vec!["optimize", "superellipse", "--vary", "n=3..1", "--maximize", "area"],
        vec!["optimize", "superellipse", "--vary", "n=1..3", "--maximize", "perimeter", "--subject-to", "area=100"],
        vec!["optimize", "superellipse", "--maximize", "area"],
        vec!["optimize", "superellipse", "--vary", "n=1..3"],
    ] {
        fails_in_one_line(&args);
    }
}

#[test]
fn stress_reports_peaks_and_writes_pictures() {
    // A circular hole of diameter 2 in a 10 × 30 plate: Howland's Kt ≈ 3.135 at d/W = 0.2.
    let svg = temp("plate.svg");
    let v = json(&["stress", "superellipse", "--n", "2", "--plate", "10,30", "--tension", "0,1", "-o", svg.to_str().unwrap(), "--json"]);
    let peak = v["max_sigma_yy"].as_f64().unwrap();
    assert!((peak - 3.135).abs() < 0.03, "{v}");
    assert!(v["unknowns"].as_u64().unwrap() > 1000 && v["location"][0].as_f64().unwrap().abs() > 0.95, "{v}");
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    let glb = temp("plate.glb");
    json(&["stress", "superellipse", "--n", "3", "--plate", "10,30", "--per-hole", "64", "-o", glb.to_str().unwrap(), "--json"]);
    assert!(supershape_io::read_glb(&std::fs::read(&glb).unwrap()).unwrap().triangles.len() > 1000);
    for args in [
        vec!["stress", "superellipse", "--a", "6", "--b", "6", "--plate", "10,30"],
        vec!["stress", "superellipse", "--plate", "10,30", "--young", "0"],
        vec!["stress", "superellipse", "--plate", "10,-3"],
        vec!["stress", "superellipse", "--plate", "10,30", "-o", "field.stl"],
    ] {
        fails_in_one_line(&args);
    }
}

#[test]
fn fit_outline_reads_points_svg_and_images_and_refuses_what_it_cannot_fit() {
    // A five-armed starfish as CSV points, as an SVG path, and as a PNG silhouette.
    let csv = temp("star.csv");
    assert!(supershape(&[
        "curve",
        "superformula",
        "--m",
        "5",
        "--n1",
        "2",
        "--n2",
        "7",
        "--n3",
        "7",
        "-o",
        csv.to_str().unwrap(),
        "--points",
        "800"
    ])
    .status
    .success());
    let overlay = temp("star_overlay.svg");
    let v = json(&["fit-outline", csv.to_str().unwrap(), "-o", overlay.to_str().unwrap(), "--json"]);
    assert_eq!(v["m"], 5, "{v}");
    for (key, exact) in [("n1", 2.0), ("n2", 7.0), ("n3", 7.0)] {
        assert!((v[key].as_f64().unwrap() - exact).abs() < 1e-3, "{key}: {v}");
    }
    let (fit, outline) = (&v["measures"]["fit"], &v["measures"]["outline"]);
    assert!((fit["area"].as_f64().unwrap() / outline["area"].as_f64().unwrap() - 1.0).abs() < 1e-3, "{v}");
    assert!(std::fs::read_to_string(&overlay).unwrap().contains("<path"));
    let svg = temp("star.svg");
    assert!(supershape(&["curve", "superformula", "--m", "5", "--n1", "2", "--n2", "7", "--n3", "7", "-o", svg.to_str().unwrap()])
        .status
        .success());
    assert_eq!(json(&["fit-outline", svg.to_str().unwrap(), "--json"])["m"], 5);
    // A generalised pair: a curve drawn with the supercircle's (cos, sin) of n = 0.6 is fitted
    // with that pair given, and with its n found.
    let pair_csv = temp("pair.csv");
    let draw =
        ["curve", "superformula", "--m", "6", "--n1", "1.5", "--n2", "3", "--n3", "3", "--functions", "supercircle", "--pair-n", "0.6"];
    assert!(supershape(&[&draw[..], &["-o", pair_csv.to_str().unwrap(), "--points", "600"]].concat()).status.success());
    let v = json(&["fit-outline", pair_csv.to_str().unwrap(), "--functions", "supercircle:0.6", "--json"]);
    assert!(v["functions"] == "supercircle:0.6" && v["relative_residual"].as_f64().unwrap() < 1e-5, "{v}");
    let v = json(&["fit-outline", pair_csv.to_str().unwrap(), "--functions", "supercircle", "--json"]);
    let found: f64 = v["functions"].as_str().unwrap().trim_start_matches("supercircle:").parse().unwrap();
    assert!((found / 0.6 - 1.0).abs() < 0.02 && v["shape"]["functions"] == "supercircle", "{v}");
    for bad in ["cot_tan", "jacobi:x", "sine"] {
        fails_in_one_line(&["fit-outline", pair_csv.to_str().unwrap(), "--functions", bad]);
    }
    // A shell: a logarithmic spiral with a five-lobed section over three turns, as a point list
    // in order; its overlay is an open path; a closed outline is no spiral of three turns.
    let shell = temp("shell.csv");
    let spiral = [
        "curve",
        "superformula",
        "--m",
        "5",
        "--n1",
        "3",
        "--n2",
        "6",
        "--n3",
        "6",
        "--modulation",
        "logarithmic",
        "--growth",
        "0.5",
        "--turns",
        "3",
    ];
    assert!(supershape(&[&spiral[..], &["-o", shell.to_str().unwrap(), "--points", "900"]].concat()).status.success());
    let shell_svg = temp("shell.svg");
    let v = json(&["fit-outline", shell.to_str().unwrap(), "--spiral", "logarithmic", "-o", shell_svg.to_str().unwrap(), "--json"]);
    let s = &v["spiral"];
    assert!(v["m"] == 5 && s["kind"] == "logarithmic" && (s["growth"].as_f64().unwrap() - 0.5).abs() < 1e-9, "{v}");
    assert!((s["turns"].as_f64().unwrap() - 3.0).abs() < 1e-6 && v["relative_residual"].as_f64().unwrap() < 1e-9, "{v}");
    let (fit, outline) = (s["arc_length"]["fit"].as_f64().unwrap(), s["arc_length"]["outline"].as_f64().unwrap());
    assert!((fit / outline - 1.0).abs() < 1e-3 && v["measures"]["fit"].is_null(), "{v}");
    let drawn = std::fs::read_to_string(&shell_svg).unwrap();
    assert!(drawn.contains("<path d=\"M") && !drawn.contains("Z\" fill=\"none\" stroke=\"#d62728\""), "a spiral's overlay is open");
    fails_in_one_line(&["fit-outline", shell.to_str().unwrap(), "--spiral", "helical"]);
    fails_in_one_line(&["fit-outline", shell.to_str().unwrap(), "--spiral", "logarithmic", "--cpoints", "2"]);
    // A rose drawn by `curve` with a phase (k = 3, three petals traced twice) comes back exactly.
    let rose = temp("rose.csv");
    let drawn = [
        "curve",
        "superformula",
        "--m",
        "0",
        "--n1",
        "2",
        "--n2",
        "2",
        "--n3",
        "2",
        "--modulation",
        "rhodonea",
        "--k",
        "3",
        "--phase",
        "0.7",
    ];
    assert!(supershape(&[&drawn[..], &["-o", rose.to_str().unwrap(), "--points", "600"]].concat()).status.success());
    let v = json(&["fit-outline", rose.to_str().unwrap(), "--rose", "--json"]);
    assert!(v["rose"]["k"] == "3" && (v["rose"]["phase"].as_f64().unwrap() - 0.7).abs() < 1e-9, "{v}");
    assert!(
        v["relative_residual"].as_f64().unwrap() < 1e-9 && v["measures"]["fit"].is_null() && v["shape"]["modulation"] == "rhodonea",
        "{v}"
    );
    fails_in_one_line(&["fit-outline", rose.to_str().unwrap(), "--rose", "--spiral", "logarithmic"]);
    // C-points: a real wing refitted with three, each with its own exponents.
    let wing = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/outlines/mosquito-wings/wing_000.csv");
    let plain = json(&["fit-outline", wing.to_str().unwrap(), "--json"]);
    let v = json(&["fit-outline", wing.to_str().unwrap(), "--cpoints", "3", "--json"]);
    let (before, after) = (plain["relative_residual"].as_f64().unwrap(), v["relative_residual"].as_f64().unwrap());
    assert!(after < 0.6 * before && v["cpoints"].as_array().unwrap().len() == 3 && v["shape"]["kind"] == "cpoints", "{before} → {v}");
    assert!(v["code"].as_str().unwrap().starts_with("cp-") && v["measures"]["fit"]["area"].as_f64().unwrap() > 0.0, "{v}");
    fails_in_one_line(&["fit-outline", wing.to_str().unwrap(), "--cpoints", "7"]);
    // The silhouette: dark where the polar radius is below the curve's.
    let star = supershape::Superformula::new(supershape::SuperformulaParams::new(supershape::Symmetry::integer(5), 2.0, 7.0, 7.0)).unwrap();
    let image = image::GrayImage::from_fn(240, 240, |x, y| {
        let (px, py) = ((x as f64 - 120.0) / 45.0, (120.0 - y as f64) / 45.0);
        let r = star.point_at_angle(py.atan2(px)).coords.norm();
        image::Luma([if px.hypot(py) <= r { 20 } else { 235 }])
    });
    let png = temp("star.png");
    image.save(&png).unwrap();
    let v = json(&["fit-outline", png.to_str().unwrap(), "--json"]);
    assert!(v["m"] == 5 && v["fold"] == 5, "{v}");
    assert!(v["relative_residual"].as_f64().unwrap() < 0.02, "{v}");
    // A folder: one CSV row per outline.
    let dir = temp("outlines");
    std::fs::create_dir_all(&dir).unwrap();
    for f in [&csv, &svg, &png] {
        std::fs::copy(f, dir.join(f.file_name().unwrap())).unwrap();
    }
    let table = temp("outlines.csv");
    assert!(supershape(&["fit-outline", dir.to_str().unwrap(), "--csv", table.to_str().unwrap()]).status.success());
    let rows = std::fs::read_to_string(&table).unwrap();
    assert_eq!(rows.lines().count(), 4, "{rows}");
    assert!(rows.lines().skip(1).all(|l| l.split(',').nth(3) == Some("5") && l.split(',').nth(8) == Some("cos_sin")), "{rows}");
    // Bad input: one line, non-zero exit.
    let write = |name: &str, text: &str| {
        let p = temp(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let empty = write("empty.csv", "");
    let collinear = write("line.csv", &(0..40).map(|k| format!("{k},{}\n", 2 * k)).collect::<String>());
    let garbage = write("garbage.csv", "1,2\n3,x\n");
    let blank = temp("blank.png");
    image::GrayImage::from_pixel(50, 50, image::Luma([200])).save(&blank).unwrap();
    for path in [&empty, &collinear, &garbage, &blank] {
        fails_in_one_line(&["fit-outline", path.to_str().unwrap()]);
    }
    // A real silhouette that is not star-shaped (legs, head and tail: rays from any centre meet
    // it more than once) is refused, saying why.
    let horse = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/outlines/horse.png");
    let o = supershape(&["fit-outline", horse.to_str().unwrap()]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("not star-shaped"), "{o:?}");
}

#[test]
fn synthetic_outlines_are_scored_against_their_truth() {
    let dir = temp("synth_outlines");
    assert!(supershape(&["synth", "--outlines", "--count", "3", "--out", dir.to_str().unwrap()]).status.success());
    let v = json(&["eval", dir.to_str().unwrap(), "--json"]);
    let sets = v["sets"].as_array().unwrap();
    assert_eq!(sets.len(), 4, "{v}");
    for set in sets {
        assert_eq!(set["outlines"], 3, "{set}");
        assert!(set["iou_above_0_95"].as_u64().unwrap() >= 2, "{set}");
    }
}

#[test]
fn manifest_shards_write_one_line_per_input_and_resume() {
    let dir = temp("dataset");
    std::fs::create_dir_all(&dir).unwrap();
    let d = dir.to_str().unwrap();
    let synth = supershape(&["synth", "--set", "clean", "--count", "4", "--points", "300", "--out", d]);
    assert!(synth.status.success());
    let manifest = dir.join("list.txt");
    std::fs::write(&manifest, "clean_000.ply\nclean_001.ply\nclean_002.ply\nclean_003.ply\nmissing.ply\n").unwrap();
    let results = dir.join("results.jsonl");
    let _ = std::fs::remove_file(&results);
    let (m, r) = (manifest.to_str().unwrap(), results.to_str().unwrap());
    for shard in ["0/2", "1/2", "1/2"] {
        let v = json(&["fit", "--manifest", m, "--shard", shard, "--out", r, "--json"]);
        let expected_new = if shard == "0/2" {
            3
        } else if v["summary"]["skipped"] == 0 {
            2
        } else {
            0
        };
        assert_eq!(v["summary"]["succeeded"].as_u64().unwrap() + v["summary"]["failed"].as_u64().unwrap(), expected_new, "{shard}: {v}");
    }
    let text = std::fs::read_to_string(&results).unwrap();
    let entries: Vec<serde_json::Value> = text.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(entries.len(), 5);
    assert_eq!(entries.iter().filter(|e| e["error"].is_string()).count(), 1);
    assert!(entries.iter().filter(|e| e["error"].is_null()).all(|e| e["superquadrics"][0]["eps1"].is_number()));
    fails_in_one_line(&["fit", "--manifest", m, "--shard", "2/2", "--out", r]);
    fails_in_one_line(&["fit", "--manifest", m]);
}

#[test]
fn deformed_clouds_synth_fit_and_eval() {
    let dir = temp("synth_deformed");
    let o = supershape(&["synth", "--set", "bend", "--count", "2", "--points", "600", "--out", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // The truth carries its deformation; the fit document of --deform does too.
    let truth: supershape_io::FitDocument = serde_json::from_str(&std::fs::read_to_string(dir.join("bend_000.json")).unwrap()).unwrap();
    assert!(truth.superquadrics[0].deformation.is_some_and(|d| d.bend > 0.0));
    let glb = temp("bent_fit.glb");
    let v = json(&["fit", dir.join("bend_000.ply").to_str().unwrap(), "--deform", "auto", "--json", "-o", glb.to_str().unwrap()]);
    assert_eq!(v["deform"]["chosen"], "deformed", "{v}");
    let fitted: supershape_io::FitDocument = serde_json::from_value(v).unwrap();
    let (t, f) = (truth.superquadrics[0].solid().unwrap(), fitted.superquadrics[0].solid().unwrap());
    let (supershape::solid::Solid::Deformed(t), supershape::solid::Solid::Deformed(f)) = (t, f) else { panic!("deformed solids") };
    assert!(supershape::fit::metrics::volumetric_iou(&t, &f, 20_000, 1) > 0.9);
    assert!(glb.exists());
    let e = json(&["eval", dir.to_str().unwrap(), "--json"]);
    let set = &e["sets"][0];
    assert_eq!(set["set"], "bend");
    assert!(set["rigid_iou_above_0.9"].is_number() && set["iou_above_0.9"].as_u64().unwrap() >= 1, "{set}");
    // A folder: every cloud fitted deformed, one entry each.
    let batch = json(&["fit", dir.to_str().unwrap(), "--deform", "both", "--json"]);
    let fits = batch["fits"].as_array().unwrap();
    assert_eq!(fits.len(), 2, "{batch}");
    assert!(fits.iter().all(|f| f["superquadrics"][0]["deformation"]["bend"].as_f64().is_some_and(|k| k > 0.0)), "{batch}");
    fails_in_one_line(&["fit", dir.join("bend_000.ply").to_str().unwrap(), "--deform", "sideways"]);
    fails_in_one_line(&["sample", "superellipsoid", "--bend", "0.2", "--spacing", "0.1", "-o", temp("bent.ply").to_str().unwrap()]);
    let o = supershape(&["sample", "superellipsoid", "--bend", "0.2", "--random", "100", "-o", temp("bent.ply").to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

//! The CLI on files other tools wrote (`tests/data/other-tools`): a CAD mesh is fitted as its
//! surface, a ring as a supertoroid, a one-part mesh abstracted as one part, every region of an
//! SVG fitted with `--all`.

mod util;

use util::{fails_in_one_line, json, other_tools, temp};

#[test]
fn a_cad_cylinder_fits_its_radius_not_45_times_it() {
    let cylinder = other_tools("cylinder.stl");
    let v = json(&["fit", &cylinder, "--json"]);
    assert_eq!(v["points"], 20_000);
    let scale: Vec<f64> = v["superquadrics"][0]["scale"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    let mut sorted = scale.clone();
    sorted.sort_by(f64::total_cmp);
    // The 32-gon's mean radius is 0.9968 of its corners'.
    assert!((sorted[0] - 0.997).abs() < 0.01 && (sorted[1] - 0.997).abs() < 0.01 && (sorted[2] - 2.0).abs() < 0.01, "{scale:?}");
    // Its vertices on request: 66 points on two rims.
    assert_eq!(json(&["fit", &cylinder, "--vertices", "--json"])["points"], 66);
    let both = util::supershape(&["fit", &cylinder, "--vertices", "--sample", "100"]);
    assert!(!both.status.success() && String::from_utf8_lossy(&both.stderr).contains("cannot be used with"));
    let parts = json(&["abstract", &cylinder, "--json"]);
    assert_eq!(parts["superquadrics"].as_array().unwrap().len(), 1, "{parts}");
}

#[test]
fn a_torus_is_fitted_as_a_supertoroid_where_auto_is_asked() {
    for file in ["torus.glb", "torus.obj"] {
        let out = temp(&format!("fitted_{file}.glb"));
        let v = json(&["fit", &other_tools(file), "--model", "auto", "--json", "-o", out.to_str().unwrap()]);
        assert_eq!(v["model"]["chosen"], "supertoroid", "{file}: {}", v["model"]);
        let e = &v["superquadrics"][0];
        let (a1, a3, a4) = (e["scale"][0].as_f64().unwrap(), e["scale"][2].as_f64().unwrap(), e["a4"].as_f64().unwrap());
        // trimesh's torus: major radius 2, tube 0.5 (its 16-gon cross-section: 0.5 at the corners).
        assert!((a1 * a4 - 2.0).abs() < 0.02 && (a1 - 0.49).abs() < 0.015 && (a3 - 0.49).abs() < 0.015, "{file}: {e}");
        assert!(supershape_io::read_glb(&std::fs::read(&out).unwrap()).unwrap().is_closed_manifold());
    }
    // Abstracted: one supertoroid, measured by eval-abstraction.
    let parts = temp("torus_parts.json");
    let doc = json(&["abstract", &other_tools("torus.obj"), "--json"]);
    assert_eq!(doc["superquadrics"].as_array().unwrap().len(), 1);
    assert!(doc["superquadrics"][0]["a4"].as_f64().unwrap() > 3.5, "{doc}");
    std::fs::write(&parts, doc.to_string()).unwrap();
    let m = json(&["eval-abstraction", &other_tools("torus.obj"), parts.to_str().unwrap(), "--json"]);
    assert!(m["chamfer_l1_over_diagonal"].as_f64().unwrap() < 0.01 && m["iou"].as_f64().unwrap() > 0.97, "{m}");
    // A box stays a superellipsoid under auto.
    assert_eq!(json(&["fit", &other_tools("box.stl"), "--model", "auto", "--json"])["model"]["chosen"], "superellipsoid");
    fails_in_one_line(&["fit", &other_tools("box.stl"), "--model", "ring"]);
    fails_in_one_line(&["fit", env!("CARGO_MANIFEST_DIR"), "--model", "supertoroid"]);
}

#[test]
fn every_region_of_an_svg_is_fitted_with_all() {
    let path = temp("two_regions.svg");
    std::fs::write(
        &path,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="100mm" height="100mm" viewBox="0 0 100 100"><circle cx="20" cy="20" r="5"/><g transform="translate(40 40)"><rect width="30" height="30" rx="5"/></g></svg>"#,
    )
    .unwrap();
    let v = json(&["fit-outline", path.to_str().unwrap(), "--all", "--json"]);
    let fits = v["fits"].as_array().unwrap();
    assert_eq!(fits.len(), 2);
    assert!(fits[0]["file"].as_str().unwrap().ends_with("#0"));
    let centre = |k: usize| [fits[k]["centre"][0].as_f64().unwrap(), fits[k]["centre"][1].as_f64().unwrap()];
    // The rectangle (larger) first, its group's translation applied; y up.
    assert!((centre(0)[0] - 55.0).abs() < 1e-6 && (centre(0)[1] + 55.0).abs() < 1e-6, "{:?}", centre(0));
    assert!((centre(1)[0] - 20.0).abs() < 1e-6 && (centre(1)[1] + 20.0).abs() < 1e-6, "{:?}", centre(1));
    assert_eq!(fits[0]["mm_per_unit"], 1.0);
    // Without --all: the largest, and a note saying so.
    let one = json(&["fit-outline", path.to_str().unwrap(), "--json"]);
    assert!(one["notes"].to_string().contains("2 filled regions"), "{}", one["notes"]);
}

//! The explorer's HTTP API, called in-process: status codes, limits, the binary mesh layout,
//! round trips through codes, variations, exports, measures and fitting an uploaded cloud.

use axum::body::Body;
use axum::http::{header, HeaderMap, Request, StatusCode};
use http_body_util::BodyExt;
use proptest::prelude::*;
use rand::SeedableRng;
use serde_json::{json, Value};
use supershape::code::{self, Decoded, Precision};
use supershape::implicit::{SceneNode, SceneShape};
use supershape::mesh::MeshOptions;
use supershape::spec::ShapeKind;
use supershape::{Pose, Shape, Superellipsoid};
use supershape_explorer::spec::{schema, Spec};
use supershape_explorer::{router, AppState, MAX_JSON_BODY, MAX_RESOLUTION, MESH_MAGIC};

struct Answer {
    status: StatusCode,
    headers: HeaderMap,
    body: Vec<u8>,
}

impl Answer {
    fn json(&self) -> Value {
        serde_json::from_slice(&self.body).unwrap_or_else(|e| panic!("not JSON ({e}): {}", String::from_utf8_lossy(&self.body)))
    }

    /// The one-line message of an error answer.
    fn error(&self) -> String {
        self.json()["error"].as_str().expect("an error message").to_string()
    }
}

fn runtime() -> tokio::runtime::Runtime {
    tokio::runtime::Builder::new_current_thread().enable_all().build().expect("a runtime")
}

fn request(method: &str, uri: &str, body: Vec<u8>) -> Answer {
    use tower::ServiceExt;
    runtime().block_on(async {
        let request =
            Request::builder().method(method).uri(uri).header(header::CONTENT_TYPE, "application/json").body(Body::from(body)).unwrap();
        let response = router(AppState::new(2)).oneshot(request).await.expect("the router never fails");
        let (parts, body) = response.into_parts();
        Answer { status: parts.status, headers: parts.headers, body: body.collect().await.expect("a body").to_bytes().to_vec() }
    })
}

fn post(uri: &str, body: Value) -> Answer {
    request("POST", uri, body.to_string().into_bytes())
}

fn get(uri: &str) -> Answer {
    request("GET", uri, Vec::new())
}

fn u32_at(bytes: &[u8], offset: usize) -> u32 {
    u32::from_le_bytes(bytes[offset..offset + 4].try_into().unwrap())
}

fn f32_at(bytes: &[u8], offset: usize) -> f32 {
    f32::from_le_bytes(bytes[offset..offset + 4].try_into().unwrap())
}

#[test]
fn serves_the_page_and_nothing_else() {
    let page = get("/");
    assert_eq!(page.status, StatusCode::OK);
    assert!(page.headers[header::CONTENT_TYPE].to_str().unwrap().starts_with("text/html"));
    assert!(String::from_utf8_lossy(&page.body).contains("Shape Explorer"));
    for asset in ["/app.js", "/style.css", "/vendor/three.js", "/vendor/three-LICENSE.txt"] {
        let answer = get(asset);
        assert_eq!(answer.status, StatusCode::OK, "{asset}");
        assert!(!answer.body.is_empty());
    }
    assert!(String::from_utf8_lossy(&get("/vendor/three-LICENSE.txt").body).contains("MIT"));
    for outside in
        ["/Cargo.toml", "/../Cargo.toml", "/%2e%2e/Cargo.toml", "/vendor/../../Cargo.toml", "/etc/passwd", "/src/lib.rs", "/assets/app.js"]
    {
        assert_eq!(get(outside).status, StatusCode::NOT_FOUND, "{outside}");
    }
}

#[test]
fn other_host_names_are_refused_unless_allowed() {
    use tower::ServiceExt;
    let answer = |state: AppState, host: &str| {
        runtime().block_on(async {
            let request = Request::get("/api/schema").header(header::HOST, host).body(Body::empty()).unwrap();
            router(state).oneshot(request).await.unwrap().status()
        })
    };
    assert_eq!(answer(AppState::new(1), "localhost:8080"), StatusCode::OK);
    assert_eq!(answer(AppState::new(1), "rebound.example:8080"), StatusCode::FORBIDDEN);
    assert_eq!(answer(AppState::new(1).with_loopback_only(false), "rebound.example:8080"), StatusCode::OK);
}

#[test]
fn the_schema_covers_every_kind_and_every_default_draws() {
    let answer = get("/api/schema");
    assert_eq!(answer.status, StatusCode::OK);
    let kinds: Vec<String> = answer.json()["kinds"].as_array().unwrap().iter().map(|k| k["kind"].as_str().unwrap().to_string()).collect();
    assert_eq!(kinds, ["superellipse", "superformula", "superellipsoid", "supertoroid", "supershape3d", "cpoints", "sweep"]);
    for k in schema() {
        let route = if k.dimension == 2 { "/api/curve" } else { "/api/mesh" };
        let answer = post(route, json!({ "shape": { "kind": k.kind } }));
        assert_eq!(answer.status, StatusCode::OK, "{}: {}", k.kind, String::from_utf8_lossy(&answer.body));
    }
}

#[test]
fn binary_mesh_layout_matches_the_library_mesh() {
    let spec = json!({"kind": "superellipsoid", "eps1": 0.5, "eps2": 1.5, "scale": [1, 2, 3], "euler_zyx_deg": [30, 0, 0]});
    let answer = post("/api/mesh", json!({ "shape": spec, "resolution": 48 }));
    assert_eq!(answer.status, StatusCode::OK);
    assert_eq!(answer.headers[header::CONTENT_TYPE], "application/octet-stream");
    let bytes = &answer.body;
    assert_eq!(&bytes[0..4], MESH_MAGIC);
    let (v, t) = (u32_at(bytes, 4) as usize, u32_at(bytes, 8) as usize);
    assert_eq!(bytes.len(), 12 + 24 * v + 12 * t);
    assert_eq!(answer.headers["x-triangles"].to_str().unwrap(), t.to_string());

    let shape = Spec::parse(&spec).unwrap().to_shape().unwrap();
    let mesh = shape.solid().unwrap().mesh(&MeshOptions::with_resolution(48)).unwrap();
    assert_eq!((v, t), (mesh.positions.len(), mesh.triangles.len()));
    for (i, p) in mesh.positions.iter().enumerate() {
        for k in 0..3 {
            assert_eq!(f32_at(bytes, 12 + 12 * i + 4 * k), p[k] as f32);
            assert_eq!(f32_at(bytes, 12 + 12 * v + 12 * i + 4 * k), mesh.normals[i][k] as f32);
        }
    }
    for (j, tri) in mesh.triangles.iter().enumerate() {
        for (k, &expected) in tri.iter().enumerate() {
            let index = u32_at(bytes, 12 + 24 * v + 12 * j + 4 * k);
            assert_eq!(index, expected);
            assert!((index as usize) < v);
        }
    }
    // The code in the header is this shape.
    let code = answer.headers["x-shape-code"].to_str().unwrap();
    assert_eq!(code::decode_text(code).unwrap(), Decoded::Shape(shape));
}

#[test]
fn bad_requests_get_400_with_a_readable_message() {
    let cases = [
        ("/api/mesh", json!({"shape": {"kind": "superellipsoid", "eps1": -1}}), "eps1"),
        ("/api/mesh", json!({"shape": {"kind": "teapot"}}), "unknown kind"),
        ("/api/mesh", json!({"shape": {"kind": "superellipsoid", "epsilon": 1}}), "\"epsilon\" is not a parameter"),
        ("/api/mesh", json!({"shape": {"kind": "superellipsoid", "scale": [1, 2]}}), "three numbers"),
        ("/api/mesh", json!({"shape": {"kind": "superellipsoid", "eps1": "big"}}), "expected a number"),
        ("/api/mesh", json!({"shape": {"kind": "superformula", "m": "7/0"}}), "m"),
        ("/api/mesh", json!({"shape": {"kind": "superellipsoid"}, "resolution": MAX_RESOLUTION + 1}), "resolution"),
        ("/api/mesh", json!({"shape": {"kind": "superellipsoid"}, "resolution": 2}), "resolution"),
        ("/api/mesh", json!({"shape": {"kind": "superellipse"}}), "2D curve"),
        ("/api/mesh", json!({"shape": {"kind": "superellipsoid"}, "colour": "red"}), "unknown field"),
        ("/api/mesh", json!({"shape": {"kind": "supershape3d", "r1": {"m": "6", "n1": 0}}}), "r1"),
        ("/api/curve", json!({"shape": {"kind": "supertoroid"}}), "not a 2D curve"),
        ("/api/curve", json!({"shape": {"kind": "superformula"}, "points": 1}), "points"),
        ("/api/curve", json!({"shape": {"kind": "superformula", "m": "3.14159"}}), "turns"),
        ("/api/export", json!({"shape": {"kind": "superellipsoid"}, "format": "exe"}), "format"),
        ("/api/export", json!({"shape": {"kind": "superellipsoid"}, "format": "svg"}), "not a 2D curve"),
        ("/api/export", json!({"shape": {"kind": "superformula"}, "format": "stl"}), "2D curve"),
        ("/api/decode", json!({"code": "sq-not-a-code"}), "code"),
        ("/api/decode", json!({"code": "sq-CAD0AdxF6APQB7gLLA"}), "check byte"),
        ("/api/variations", json!({"shape": {"kind": "superellipsoid"}, "strength": 0}), "strength"),
        ("/api/measures", json!({"shape": []}), "JSON object"),
    ];
    for (route, body, needle) in cases {
        let answer = post(route, body.clone());
        assert_eq!(answer.status, StatusCode::BAD_REQUEST, "{route} {body}");
        let message = answer.error();
        assert!(message.contains(needle), "{route} {body}: {message:?} lacks {needle:?}");
        assert!(!message.contains('\n'), "one line: {message:?}");
    }
    let garbage = request("POST", "/api/mesh", b"{not json".to_vec());
    assert_eq!(garbage.status, StatusCode::BAD_REQUEST);
    assert!(garbage.error().contains("invalid request"));
}

/// Errors echo their input in short form: one line of at most 200 characters.
#[test]
fn error_messages_stay_short() {
    let long = "9".repeat(5000);
    let cases = [
        json!({"shape": {"kind": "superformula", "m": long}}),
        json!({"shape": {"kind": long}}),
        json!({"shape": {"kind": "superellipse", "n": 1e-300}}),
        json!({"shape": {"kind": "superellipse", "n": 1e300}}),
        json!({"shape": {"kind": "superellipsoid", long.clone(): 1}}),
        json!({"shape": {"kind": "supershape3d", "r1": long}}),
    ];
    for body in cases {
        let answer = post("/api/curve", body.clone());
        assert_eq!(answer.status, StatusCode::BAD_REQUEST);
        let message = answer.error();
        assert!(message.chars().count() <= 200 && !message.contains('\n'), "{} characters: {message:.300}", message.chars().count());
    }
}

#[test]
fn a_scene_code_is_refused_politely() {
    let leaf: SceneShape = serde_json::from_value(json!({"kind": "superellipsoid", "eps1": 1, "eps2": 1})).unwrap();
    let scene = code::to_text(&code::encode_scene(&SceneNode::Shape(leaf), Precision::Auto).unwrap()).unwrap();
    let answer = post("/api/decode", json!({ "code": scene }));
    assert_eq!(answer.status, StatusCode::BAD_REQUEST);
    assert!(answer.error().contains("scene"), "{}", answer.error());
}

#[test]
fn bodies_beyond_the_limit_are_refused() {
    let padding = "x".repeat(MAX_JSON_BODY + 1);
    let answer = post("/api/mesh", json!({ "shape": { "kind": "superellipsoid" }, "pad": padding }));
    assert_eq!(answer.status, StatusCode::PAYLOAD_TOO_LARGE);
    assert!(answer.error().contains("limit"), "{}", answer.error());
    // Other refusals of the framework are JSON too.
    let wrong_method = get("/api/mesh");
    assert_eq!(wrong_method.status, StatusCode::METHOD_NOT_ALLOWED);
    assert!(!wrong_method.error().is_empty());
    let bad_query = request("POST", "/api/fit?name=a.xyz&parts=all", b"0 0 0".to_vec());
    assert_eq!(bad_query.status, StatusCode::BAD_REQUEST);
    assert!(bad_query.error().contains("parts"), "{}", bad_query.error());
}

#[test]
fn codes_round_trip_through_the_api() {
    let shapes = [
        json!({"kind": "superellipse", "a": 2, "b": 1, "n": 4.394}),
        json!({"kind": "superellipse", "a": 1, "b": 1, "n": 0.5, "ny": 3}),
        json!({"kind": "superformula", "m": "7/6", "n1": 0.3, "n2": 0.3, "n3": 0.3}),
        json!({"kind": "superformula", "m": 5, "m2": "3", "n1": 2, "n2": 7, "n3": 7, "alpha": 0.25, "modulation": "archimedean", "growth": 0.5, "turns": 4}),
        json!({"kind": "superformula", "m": "4", "modulation": "rhodonea", "k": "3/2"}),
        json!({"kind": "superellipsoid", "eps1": 0.1, "eps2": 1.9, "scale": [1, 2, 3], "translation": [1, -2, 0.5], "euler_zyx_deg": [90, 0, 45]}),
        json!({"kind": "supertoroid", "eps1": 0.3, "eps2": 1, "a4": 3}),
        json!({"kind": "supertoroid", "eps1": 1, "eps2": 1, "euler_zyx_deg": [180, 85, 59]}),
        json!({"kind": "superellipsoid", "euler_zyx_deg": [-179.5, -89, 180]}),
        json!({"kind": "supershape3d", "r1": {"m": "5", "n1": 0.2, "n2": 1.7, "n3": 1.7}, "torus": 2, "twist": 0.5}),
    ];
    for shape in shapes {
        let code = post("/api/encode", json!({ "shape": shape }));
        assert_eq!(code.status, StatusCode::OK, "{shape}: {}", String::from_utf8_lossy(&code.body));
        let code = code.json()["code"].as_str().unwrap().to_string();
        let decoded = post("/api/decode", json!({ "code": code }));
        assert_eq!(decoded.status, StatusCode::OK);
        let decoded = decoded.json();
        assert_eq!(decoded["code"], code.as_str());
        assert_eq!(Spec::parse(&decoded["shape"]).unwrap(), Spec::parse(&shape).unwrap(), "{code}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Designer-typed values (three decimals) survive spec → shape → code → shape → spec exactly.
    #[test]
    fn superellipsoid_specs_survive_codes(
        eps in (1u32..=2000, 1u32..=2000),
        scale in prop::array::uniform3(10u32..=5000),
        angles in prop::array::uniform3(-179i32..=180), // ±180° are one angle: decoding gives +180
        t in prop::array::uniform3(-2000i32..=2000),
    ) {
        let milli = |x: i64| x as f64 / 1000.0;
        let spec = Spec::parse(&json!({
            "kind": "superellipsoid", "eps1": milli(eps.0.into()), "eps2": milli(eps.1.into()),
            "scale": scale.map(|s| milli(s.into())), "translation": t.map(|x| milli(x.into())),
            "euler_zyx_deg": [angles[0], angles[1].clamp(-89, 89), angles[2]],
        })).unwrap();
        let shape = spec.to_shape().unwrap();
        let text = code::encode_text(&shape, Precision::Auto).unwrap();
        let Decoded::Shape(back) = code::decode_text(&text).unwrap() else { panic!("a shape") };
        prop_assert_eq!(Spec::from_shape(&back), spec);
    }

    /// Any spec the parser accepts either builds a shape or is refused with a typed error: never a panic.
    #[test]
    fn arbitrary_superformula_values_never_panic(m in -5.0f64..50.0, n1 in -3.0f64..50.0, n2 in -1.0f64..50.0, a in -1.0f64..5.0) {
        if let Ok(spec) = Spec::parse(&json!({"kind": "superformula", "m": m, "n1": n1, "n2": n2, "a": a})) {
            let _ = spec.to_shape();
        }
    }
}

#[test]
fn variations_are_nine_distinct_valid_neighbours() {
    let base = json!({"kind": "superformula", "m": "6", "n1": 1, "n2": 7, "n3": 8});
    let answer = post("/api/variations", json!({ "shape": base, "seed": 7 }));
    assert_eq!(answer.status, StatusCode::OK);
    let variations = answer.json()["variations"].as_array().unwrap().clone();
    assert_eq!(variations.len(), 9);
    let original = Spec::parse(&base).unwrap();
    let mut seen = Vec::new();
    for v in &variations {
        let spec = Spec::parse(&v["shape"]).unwrap();
        assert_ne!(spec, original);
        assert!(!seen.contains(&spec), "repeated variation");
        seen.push(spec.clone());
        // Only the parameters it names changed.
        let changed: Vec<&str> = v["changed"].as_array().unwrap().iter().map(|c| c.as_str().unwrap()).collect();
        assert!((1..=3).contains(&changed.len()));
        for p in &original.schema().params {
            if !changed.contains(&p.name) {
                assert_eq!(spec.get(p.name), original.get(p.name), "{} changed but is not listed in {changed:?}", p.name);
            }
        }
        // Its code is compact and decodes to exactly it.
        let code = v["code"].as_str().unwrap();
        let Decoded::Shape(shape) = code::decode_text(code).unwrap() else { panic!("a shape") };
        assert_eq!(Spec::from_shape(&shape), spec);
        assert!(code.len() <= 3 + 24, "{code} is not compact");
    }
    // Seeded: the same request gives the same nine, another seed others.
    assert_eq!(post("/api/variations", json!({ "shape": base, "seed": 7 })).json()["variations"], Value::Array(variations.clone()));
    assert_ne!(post("/api/variations", json!({ "shape": base, "seed": 8 })).json()["variations"], Value::Array(variations));
}

#[test]
fn variations_move_the_function_pair() {
    // Jacobi's modulus and a polynomial's coefficients are knobs; every variation stays valid.
    let cases = [
        (json!({"kind": "superformula", "m": "6", "n1": 1, "n2": 4, "n3": 4, "functions": "jacobi", "modulus": 0.7}), "modulus"),
        (json!({"kind": "superformula", "m": "4", "n1": 1, "n2": 2, "n3": 2, "functions": "polynomial", "turns": 0.5}), "poly1["),
        (
            json!({"kind": "supershape3d", "r1": {"m": "6", "n1": 1, "n2": 3, "n3": 3, "functions": "supercircle", "pair_n": 3}, "r2": "4,2,2,2"}),
            "r1.pair_n",
        ),
    ];
    for (base, knob) in cases {
        let base = Spec::parse(&base).unwrap();
        let mut moved = false;
        for seed in 0..10 {
            for v in supershape_explorer::variation::variations(&base, seed, 1.0, 9).unwrap() {
                v.shape.to_shape().unwrap();
                moved |= v.changed.iter().any(|c| c.starts_with(knob));
            }
        }
        assert!(moved, "no variation moved {knob}");
    }
}

#[test]
fn variations_reach_integer_and_rational_symmetries() {
    let base = Spec::parse(&json!({"kind": "superformula", "m": "5"})).unwrap();
    let (mut integer, mut rational) = (false, false);
    for seed in 0..20 {
        for v in supershape_explorer::variation::variations(&base, seed, 1.0, 9).unwrap() {
            if v.changed.iter().any(|c| c == "m") {
                let m = v.shape.get("m").as_str().unwrap().to_string();
                rational |= m.contains('/');
                integer |= !m.contains('/') && m != "5";
            }
        }
    }
    assert!(integer && rational, "integer m seen: {integer}, rational m seen: {rational}");
}

#[test]
fn variations_of_a_supershape_change_its_factors_not_its_pose() {
    let base = Spec::default_of(ShapeKind::Supershape3d);
    for v in supershape_explorer::variation::variations(&base, 3, 1.5, 9).unwrap() {
        assert_eq!(v.shape.get("translation"), base.get("translation"));
        assert_eq!(v.shape.get("euler_zyx_deg"), base.get("euler_zyx_deg"));
        v.shape.to_shape().unwrap();
    }
}

#[test]
fn exports_are_files_of_their_format() {
    let solid = json!({"kind": "supertoroid", "eps1": 0.5, "eps2": 1});
    let glb = post("/api/export", json!({ "shape": solid, "format": "glb", "resolution": 32 }));
    assert_eq!(glb.status, StatusCode::OK);
    assert_eq!(&glb.body[0..4], b"glTF");
    assert_eq!(glb.headers[header::CONTENT_TYPE], "model/gltf-binary");
    let disposition = glb.headers[header::CONTENT_DISPOSITION].to_str().unwrap();
    assert!(disposition.starts_with("attachment; filename=\"st-") && disposition.ends_with(".glb\""), "{disposition}");
    let mesh = supershape_io::read_glb(&glb.body).unwrap();

    let stl = post("/api/export", json!({ "shape": solid, "format": "stl", "resolution": 32 }));
    assert_eq!(stl.body.len(), 84 + 50 * mesh.triangles.len());
    let obj = post("/api/export", json!({ "shape": solid, "format": "obj", "resolution": 32 }));
    assert_eq!(String::from_utf8_lossy(&obj.body).lines().filter(|l| l.starts_with("f ")).count(), mesh.triangles.len());
    let ply = post("/api/export", json!({ "shape": solid, "format": "ply", "resolution": 32 }));
    assert!(ply.body.starts_with(b"ply\n"));

    let svg =
        post("/api/export", json!({ "shape": {"kind": "superformula", "m": "7/6", "n1": 0.3, "n2": 0.3, "n3": 0.3}, "format": "svg" }));
    assert_eq!(svg.status, StatusCode::OK);
    assert_eq!(svg.headers[header::CONTENT_TYPE], "image/svg+xml");
    let text = String::from_utf8(svg.body).unwrap();
    assert!(text.contains("<svg") && text.trim_end().ends_with("</svg>"));
}

#[test]
fn a_set_of_parts_exports_as_one_file() {
    let parts = json!([
        {"kind": "superellipsoid", "eps1": 0.5, "eps2": 1, "scale": [1, 0.5, 0.3]},
        {"kind": "superellipsoid", "eps1": 0.2, "scale": [0.3, 0.3, 1], "translation": [2, 0, 0], "euler_zyx_deg": [30, 0, 0]},
        {"kind": "supertoroid", "eps1": 0.5, "eps2": 1, "a4": 3},
    ]);
    // One GLB node per part, each the part's own mesh.
    let glb = post("/api/export-parts", json!({ "parts": parts, "format": "glb", "resolution": 32 }));
    assert_eq!(glb.status, StatusCode::OK);
    let json_length = u32_at(&glb.body, 12) as usize;
    let gltf: Value = serde_json::from_slice(&glb.body[20..20 + json_length]).unwrap();
    assert_eq!(gltf["nodes"].as_array().unwrap().len(), 3);
    assert_eq!(gltf["nodes"][1]["name"], "part 2");
    // The scene code of their union decodes into the same parts.
    let scene = post("/api/export-parts", json!({ "parts": parts, "format": "scene" })).json();
    let code = scene["code"].as_str().unwrap();
    assert!(code.starts_with("cs-") && scene["scene"]["root"]["op"] == "union", "{scene}");
    let decoded = post("/api/decode", json!({ "code": code })).json();
    let reopened = decoded["parts"].as_array().unwrap();
    assert_eq!(reopened.len(), 3);
    for (part, given) in reopened.iter().zip(parts.as_array().unwrap()) {
        assert_eq!(Spec::parse(&part["shape"]).unwrap(), Spec::parse(given).unwrap());
    }
    // A set with a subtracted part (a cup: a block less a bore): the GLB is the carved solid,
    // one mesh; the scene is the difference, and decodes into both lists.
    let cup = json!([{"kind": "superellipsoid", "eps1": 0.1, "scale": [1, 1, 1]}]);
    let hollow = json!([{"kind": "superellipsoid", "eps1": 0.1, "scale": [0.8, 0.8, 1], "translation": [0, 0, 0.3]}]);
    let glb = post("/api/export-parts", json!({ "parts": cup, "subtracted": hollow, "format": "glb", "resolution": 48 }));
    assert_eq!(glb.status, StatusCode::OK, "{}", String::from_utf8_lossy(&glb.body));
    let json_length = u32_at(&glb.body, 12) as usize;
    let gltf: Value = serde_json::from_slice(&glb.body[20..20 + json_length]).unwrap();
    assert_eq!(gltf["nodes"].as_array().unwrap().len(), 1);
    assert_eq!(gltf["nodes"][0]["name"], "carved solid");
    let scene = post("/api/export-parts", json!({ "parts": cup, "subtracted": hollow, "format": "scene" })).json();
    assert_eq!(scene["scene"]["root"]["op"], "difference", "{scene}");
    let decoded = post("/api/decode", json!({ "code": scene["code"] })).json();
    assert_eq!(Spec::parse(&decoded["parts"][0]["shape"]).unwrap(), Spec::parse(&cup[0]).unwrap());
    assert_eq!(decoded["subtracted"].as_array().unwrap().len(), 1);
    assert_eq!(Spec::parse(&decoded["subtracted"][0]["shape"]).unwrap(), Spec::parse(&hollow[0]).unwrap());
    let bad = post("/api/export-parts", json!({ "parts": cup, "subtracted": [{"kind": "superformula"}], "format": "glb" }));
    assert!(bad.json()["error"].as_str().unwrap().contains("subtracted part 1"), "{}", bad.json());
    // A curve is not a part; nor is an empty set.
    let curve = post("/api/export-parts", json!({ "parts": [{"kind": "superformula"}], "format": "glb" }));
    assert_eq!(curve.status, StatusCode::BAD_REQUEST);
    assert!(curve.json()["error"].as_str().unwrap().contains("part 1"));
    assert_eq!(post("/api/export-parts", json!({ "parts": [], "format": "glb" })).status, StatusCode::BAD_REQUEST);
}

#[test]
fn measures_are_the_library_report() {
    let sphere = post("/api/measures", json!({"shape": {"kind": "superellipsoid"}})).json();
    assert!((sphere["volume"].as_f64().unwrap() - 4.0 / 3.0 * std::f64::consts::PI).abs() < 1e-12);
    assert!((sphere["surface_area"].as_f64().unwrap() - 4.0 * std::f64::consts::PI).abs() < 1e-7);
    assert_eq!(sphere["inertia"][0][0].as_f64().unwrap(), sphere["inertia"][2][2].as_f64().unwrap());
    let ellipse =
        post("/api/measures", json!({"shape": {"kind": "superformula", "m": "4", "n1": 2, "n2": 2, "n3": 2, "a": 2, "b": 1}})).json();
    assert!((ellipse["area"].as_f64().unwrap() - 2.0 * std::f64::consts::PI).abs() < 1e-9);
    assert!((ellipse["perimeter"].as_f64().unwrap() - 9.688448220547676).abs() < 1e-8);
    // A supertoroid: exact volume, mesh estimates of the rest, close to the exact ones.
    let torus = post("/api/measures", json!({"shape": {"kind": "supertoroid", "a4": 3}})).json();
    let (volume, area) = (torus["volume"].as_f64().unwrap(), torus["mesh_surface_area"].as_f64().unwrap());
    let pi2 = std::f64::consts::PI.powi(2);
    assert!((volume - 2.0 * pi2 * 3.0).abs() < 1e-9, "torus volume {volume}");
    assert!((area / (4.0 * pi2 * 3.0) - 1.0).abs() < 1e-3, "torus area {area}");
    assert!(torus["mesh_inertia"][2][2].as_f64().unwrap() > torus["mesh_inertia"][0][0].as_f64().unwrap());
    assert!(sphere.get("mesh_surface_area").is_none(), "the superellipsoid has exact measures only");
    let square_ish = post("/api/measures", json!({"shape": {"kind": "superellipse", "n": 1}})).json();
    assert!((square_ish["pi_n"].as_f64().unwrap() - 2.0 * 2f64.sqrt()).abs() < 1e-9);
}

#[test]
fn an_uploaded_bent_cloud_is_fitted_bent_and_its_deformation_shown() {
    use supershape::solid::{Bend, Deformation, DeformedSuperellipsoid};
    let base = Superellipsoid::new(0.5, 1.0, [0.3, 0.3, 1.2]).unwrap();
    let truth =
        DeformedSuperellipsoid::new(base, Deformation { taper: [0.0, 0.0], bend: Bend { curvature: 0.9, angle_deg: 40.0 } }).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let text: String = supershape::sample::random_deformed_surface_samples_at(&truth, 2000, 128, &mut rng)
        .unwrap()
        .iter()
        .map(|p| format!("{} {} {}\n", p.x, p.y, p.z))
        .collect();
    let answer = request("POST", "/api/fit?name=bent.xyz&parts=one-deformed", text.clone().into_bytes());
    assert_eq!(answer.status, StatusCode::OK, "{}", String::from_utf8_lossy(&answer.body));
    let result = answer.json();
    let deformation = &result["fit"]["superquadrics"][0]["deformation"];
    assert!((deformation["bend"].as_f64().unwrap() - 0.9).abs() < 0.05, "{deformation}");
    // The part is the bent shape itself, with a code that reopens it.
    let Shape::Deformed(fitted) = Spec::parse(&result["parts"][0]["shape"]).unwrap().to_shape().unwrap() else { panic!("a bent part") };
    assert!(supershape::fit::metrics::volumetric_iou(&fitted, &truth, 20_000, 2) > 0.95);
    assert!(result["parts"][0]["code"].as_str().is_some_and(|c| c.starts_with("sq-")), "{}", result["parts"][0]);
    // The rigid choice stays rigid.
    let rigid = request("POST", "/api/fit?name=bent.xyz&parts=one", text.into_bytes()).json();
    assert!(rigid["fit"]["superquadrics"][0].get("deformation").is_none());
}

#[test]
fn an_uploaded_cloud_of_two_parts_is_abstracted_into_two() {
    let truth = [
        Superellipsoid::new(0.3, 1.0, [0.6, 0.6, 0.3]).unwrap(),
        Superellipsoid::new(1.0, 0.3, [0.3, 0.3, 0.8]).unwrap().with_pose(Pose::translation(2.0, 0.0, 0.0)).unwrap(),
    ];
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    let text: String = truth
        .iter()
        .flat_map(|s| supershape::sample::random_surface_samples(s, 2500, &mut rng).unwrap())
        .map(|p| format!("{} {} {}\n", p.x, p.y, p.z))
        .collect();
    let answer = request("POST", "/api/fit?name=two.xyz&parts=many", text.into_bytes());
    assert_eq!(answer.status, StatusCode::OK, "{}", String::from_utf8_lossy(&answer.body));
    let result = answer.json();
    let parts = result["parts"].as_array().unwrap();
    assert_eq!(parts.len(), 2, "{}", result["fit"]);
    assert!(result["fit"]["coverage"].as_f64().unwrap() > 0.95);
    // Two overlapping solids, no hollow: nothing subtracted (the browser test drops a cup).
    assert_eq!(result["subtracted"].as_array().map(Vec::len), Some(0));
    for t in &truth {
        let best = parts
            .iter()
            .map(|p| {
                let Shape::Superellipsoid(s) = Spec::parse(&p["shape"]).unwrap().to_shape().unwrap() else { panic!("a superellipsoid") };
                supershape::fit::metrics::volumetric_iou(t, &s, 20_000, 2)
            })
            .fold(0.0, f64::max);
        assert!(best > 0.9, "IoU {best}");
    }
    let shares: f64 = parts.iter().map(|p| p["share"].as_f64().unwrap()).sum();
    assert!(shares > 0.95 && shares <= 1.0, "{shares}");
}

#[test]
fn an_uploaded_cloud_is_fitted() {
    let truth = Superellipsoid::new(0.4, 1.2, [0.5, 1.0, 1.5]).unwrap().with_pose(Pose::translation(0.3, -0.2, 0.1)).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let points = supershape::sample::random_surface_samples(&truth, 3000, &mut rng).unwrap();
    let text: String = points.iter().map(|p| format!("{} {} {}\n", p.x, p.y, p.z)).collect();
    let answer = request("POST", "/api/fit?name=scan.xyz", text.into_bytes());
    assert_eq!(answer.status, StatusCode::OK, "{}", String::from_utf8_lossy(&answer.body));
    let result = answer.json();
    assert_eq!(result["fit"]["points"], 3000);
    assert_eq!(result["points"].as_array().unwrap().len(), 3 * 3000);
    assert_eq!(result["parts"].as_array().unwrap().len(), 1);
    let Shape::Superellipsoid(fitted) = Spec::parse(&result["parts"][0]["shape"]).unwrap().to_shape().unwrap() else {
        panic!("a superellipsoid")
    };
    let iou = supershape::fit::metrics::volumetric_iou(&truth, &fitted, 20_000, 1);
    assert!(iou > 0.95, "IoU {iou}");

    let bad = request("POST", "/api/fit?name=scan.xyz", b"1 2\nnot numbers\n".to_vec());
    assert_eq!(bad.status, StatusCode::BAD_REQUEST);
    assert!(bad.error().contains("scan.xyz") || bad.error().contains("xyz"), "{}", bad.error());
    let unknown = request("POST", "/api/fit?name=scan.docx", b"hello".to_vec());
    assert_eq!(unknown.status, StatusCode::BAD_REQUEST);
    assert!(unknown.error().contains("expected .ply"), "{}", unknown.error());
    let nameless = request("POST", "/api/fit", b"1 2 3".to_vec());
    assert_eq!(nameless.status, StatusCode::BAD_REQUEST);
    assert!(nameless.error().contains("name"), "{}", nameless.error());
    let empty = request("POST", "/api/fit?name=scan.ply", Vec::new());
    assert_eq!(empty.status, StatusCode::BAD_REQUEST);
}

#[test]
fn a_dropped_outline_becomes_its_superformula() {
    // A five-armed star, moved to (3, −2): the fit comes back as the current shape about its centre.
    let star = supershape::Superformula::new(supershape::SuperformulaParams::new(supershape::Symmetry::integer(5), 2.0, 7.0, 7.0)).unwrap();
    let csv: String = (0..600)
        .map(|k| {
            let p = star.point_at_angle(std::f64::consts::TAU * k as f64 / 600.0);
            format!("{},{}\n", p.x + 3.0, p.y - 2.0)
        })
        .collect();
    let answer = request("POST", "/api/fit-outline?name=star.csv", csv.into_bytes());
    assert_eq!(answer.status, StatusCode::OK, "{}", answer.error());
    let v = answer.json();
    assert_eq!(v["fit"]["m"], 5, "{v}");
    assert!((v["fit"]["centre"][0].as_f64().unwrap() - 3.0).abs() < 1e-6 && v["fit"]["relative_residual"].as_f64().unwrap() < 1e-4, "{v}");
    assert_eq!(v["shape"]["kind"], "superformula");
    assert_eq!(v["points"].as_array().unwrap().len(), 1200);
    let bad = request("POST", "/api/fit-outline?name=line.csv", b"0,0\n1,1\n2,2\n3,3\n4,4\n5,5\n6,6\n7,7\n8,8\n".to_vec());
    assert_eq!(bad.status, StatusCode::BAD_REQUEST);
    assert!(bad.error().contains("line"), "{}", bad.error());
}

#[test]
fn a_dropped_outline_is_fitted_with_cpoints_as_a_spiral_or_as_a_rose() {
    // The same star with two C-points: the shape comes back as a C-point curve.
    let star = supershape::Superformula::new(supershape::SuperformulaParams::new(supershape::Symmetry::integer(5), 2.0, 7.0, 7.0)).unwrap();
    let csv: String = (0..600)
        .map(|k| {
            let p = star.point_at_angle(std::f64::consts::TAU * k as f64 / 600.0);
            format!("{},{}\n", p.x, p.y)
        })
        .collect();
    let answer = request("POST", "/api/fit-outline?name=star.csv&cpoints=2", csv.into_bytes());
    assert_eq!(answer.status, StatusCode::OK, "{}", answer.error());
    let v = answer.json();
    assert!(v["shape"]["kind"] == "cpoints" && v["fit"]["cpoints"] == 2 && v["fit"]["relative_residual"].as_f64().unwrap() < 1e-4, "{v}");
    // A logarithmic spiral traced in order: growth and turns come back.
    let mut params = supershape::SuperformulaParams::new(supershape::Symmetry::integer(4), 2.0, 2.0, 2.0);
    params.modulation = supershape::curve::Modulation::Logarithmic { growth: 0.4 };
    params.turns = Some(2.5);
    let shell = supershape::Superformula::new(params).unwrap();
    let csv: String = (0..500)
        .map(|k| {
            let p = shell.point_at_angle(std::f64::consts::TAU * 2.5 * k as f64 / 499.0);
            format!("{},{}\n", p.x, p.y)
        })
        .collect();
    let answer = request("POST", "/api/fit-outline?name=shell.csv&spiral=logarithmic", csv.into_bytes());
    assert_eq!(answer.status, StatusCode::OK, "{}", answer.error());
    let v = answer.json();
    assert!((v["fit"]["growth"].as_f64().unwrap() - 0.4).abs() < 1e-6 && (v["fit"]["turns"].as_f64().unwrap() - 2.5).abs() < 1e-6, "{v}");
    assert_eq!(v["shape"]["modulation"], "logarithmic");
    let bad = request("POST", "/api/fit-outline?name=shell.csv&spiral=conical", b"0,0\n1,0\n".to_vec());
    assert_eq!(bad.status, StatusCode::BAD_REQUEST);
    // A four-petal rose (k = 2), turned by its phase: k and the phase come back in the shape.
    let mut params = supershape::SuperformulaParams::new(supershape::Symmetry::integer(0), 2.0, 2.0, 2.0);
    params.modulation = supershape::curve::Modulation::Rhodonea { k: supershape::Symmetry::integer(2), phase: 0.5 };
    let rose = supershape::Superformula::new(params).unwrap();
    let csv: String = (0..400)
        .map(|k| {
            let p = rose.point_at_angle(std::f64::consts::TAU * k as f64 / 400.0);
            format!("{},{}\n", p.x, p.y)
        })
        .collect();
    let answer = request("POST", "/api/fit-outline?name=rose.csv&rose=true", csv.into_bytes());
    assert_eq!(answer.status, StatusCode::OK, "{}", answer.error());
    let v = answer.json();
    assert!(
        v["fit"]["rose_k"] == "2" && v["shape"]["modulation"] == "rhodonea" && v["fit"]["relative_residual"].as_f64().unwrap() < 1e-6,
        "{v}"
    );
    // cos(2φ + δ + π) draws the same curve (the petals change branch): the phase is δ modulo π.
    let off = (v["shape"]["phase"].as_f64().unwrap() - 0.5).rem_euclid(std::f64::consts::PI);
    assert!(off.min(std::f64::consts::PI - off) < 1e-6, "{v}");
}

#[test]
fn cpoint_curves_are_edited_drawn_and_coded() {
    // The text form and the list form both read; the answer carries every C-point's parameters.
    let shape = json!({"kind": "cpoints", "cpoints": "0:4,100,100,100;180:5,0.4,1.7,1.7", "transition": "hermite"});
    let answer = post("/api/curve", json!({ "shape": shape, "points": 500 }));
    assert_eq!(answer.status, StatusCode::OK, "{}", String::from_utf8_lossy(&answer.body));
    let code = answer.json()["code"].as_str().unwrap().to_string();
    assert!(code.starts_with("cp-"));
    let decoded = post("/api/decode", json!({ "code": code }));
    assert_eq!(decoded.status, StatusCode::OK);
    let spec = &decoded.json()["shape"];
    assert_eq!(spec["transition"], "hermite");
    assert_eq!(spec["cpoints"][1]["angle"], 180.0);
    assert_eq!(spec["cpoints"][1]["n1"], 0.4);
    assert!(spec["cpoints"][0]["a"].is_number(), "every factor parameter is filled: {spec}");
    // Angles that do not increase are a clear error.
    let bad = post("/api/curve", json!({ "shape": {"kind": "cpoints", "cpoints": "90:4,1,1,1;10:5,1,1,1"} }));
    assert_eq!(bad.status, StatusCode::BAD_REQUEST);
    assert!(bad.json()["error"].as_str().unwrap().contains("angles increase"));
}

#[test]
fn cpoint_factors_mesh_decode_and_vary() {
    // A 3D supershape whose cross-section changes symmetry from 3 to 5, and a sweep from a
    // square into a star: meshed, coded, decoded to the same filled factor, varied.
    let cases = [
        json!({"kind": "supershape3d", "r1": {"kind": "cpoints", "cpoints": "0:3,2,4,4;180:5,2,7,7"}, "r2": "4,2,2,2"}),
        json!({"kind": "sweep", "start": {"kind": "cpoints", "cpoints": "0:4,100,100,100;180:4,0.6,1.5,1.5", "transition": "cosine"}, "length": 2}),
    ];
    for shape in cases {
        let answer = post(
            "/api/decode",
            json!({ "code": code::encode_text(&Spec::parse(&shape).unwrap().to_shape().unwrap(), code::Precision::Auto).unwrap() }),
        );
        assert_eq!(answer.status, StatusCode::OK, "{}", String::from_utf8_lossy(&answer.body));
        let decoded = Spec::parse(&answer.json()["shape"]).unwrap();
        assert_eq!(decoded, Spec::parse(&shape).unwrap());
        let factor = decoded.get(decoded.schema().params[0].name);
        assert_eq!(factor["kind"], "cpoints", "{factor}");
        assert!(factor["cpoints"][1]["a"].is_number(), "every C-point parameter is filled: {factor}");
        let mesh = post("/api/mesh", json!({ "shape": shape, "resolution": 48 }));
        assert_eq!(mesh.status, StatusCode::OK, "{}", String::from_utf8_lossy(&mesh.body));
        let mut moved = false;
        for seed in 0..4 {
            for v in supershape_explorer::variation::variations(&decoded, seed, 1.0, 9).unwrap() {
                v.shape.to_shape().unwrap();
                moved |= v.changed.iter().any(|c| c.contains(".cpoints["));
            }
        }
        assert!(moved, "no variation moved a C-point of the factor");
    }
    // A factor of another kind is a clear error.
    let bad = post("/api/mesh", json!({ "shape": {"kind": "supershape3d", "r1": {"kind": "superellipsoid"}} }));
    assert_eq!(bad.status, StatusCode::BAD_REQUEST);
}

#[test]
fn deformed_superellipsoids_are_edited_coded_and_varied() {
    // The superellipsoid's taper and bend are parameters of the page: a bent shape meshes, its
    // code reopens it, and variations move the deformation too.
    let shape =
        json!({"kind": "superellipsoid", "eps1": 0.8, "eps2": 1, "scale": [0.5, 0.5, 2], "taper_x": -0.5, "bend": 0.4, "bend_angle": 30});
    let mesh = post("/api/mesh", json!({ "shape": shape, "resolution": 48 }));
    assert_eq!(mesh.status, StatusCode::OK, "{}", String::from_utf8_lossy(&mesh.body));
    let spec = Spec::parse(&shape).unwrap();
    let text = code::encode_text(&spec.to_shape().unwrap(), code::Precision::Auto).unwrap();
    let decoded = post("/api/decode", json!({ "code": text }));
    assert_eq!(Spec::parse(&decoded.json()["shape"]).unwrap(), spec);
    let mut moved = false;
    for seed in 0..6 {
        for v in supershape_explorer::variation::variations(&spec, seed, 1.0, 9).unwrap() {
            v.shape.to_shape().unwrap();
            moved |= v.changed.iter().any(|c| c.starts_with("taper") || c.starts_with("bend"));
        }
    }
    assert!(moved, "no variation moved the deformation");
    // A bend tighter than the shape is wide is a clear error.
    let bad = post("/api/mesh", json!({ "shape": {"kind": "superellipsoid", "bend": 3.0} }));
    assert_eq!(bad.status, StatusCode::BAD_REQUEST);
    assert!(bad.json()["error"].as_str().unwrap().contains("bend"));
}

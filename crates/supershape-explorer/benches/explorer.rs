//! The explorer's hot paths: a ~100 k-triangle mesh from a spec to the bytes sent (the issue's
//! target: ≤ 50 ms server time), the same through the whole HTTP stack, nine variations, and a
//! curve.

use axum::body::Body;
use axum::http::Request;
use criterion::{criterion_group, criterion_main, Criterion};
use http_body_util::BodyExt;
use serde_json::json;
use supershape::mesh::MeshOptions;
use supershape_explorer::{mesh_bytes, router, variation, AppState, Spec};
use tower::ServiceExt;

fn bench(c: &mut Criterion) {
    // The page's default shape at its top quality.
    let spec = json!({"kind": "supershape3d", "twist": 0.3});
    let triangles =
        Spec::parse(&spec).unwrap().to_shape().unwrap().solid().unwrap().mesh(&MeshOptions::with_resolution(512)).unwrap().triangles.len();
    assert!((100_000..130_000).contains(&triangles), "{triangles} triangles");
    let mut group = c.benchmark_group("explorer");
    group.sample_size(20);
    group.bench_function("mesh 114k triangles: spec to bytes", |b| {
        b.iter(|| {
            let shape = Spec::parse(&spec).unwrap().to_shape().unwrap();
            mesh_bytes(&shape.solid().unwrap().mesh(&MeshOptions::with_resolution(512)).unwrap())
        })
    });
    let runtime = tokio::runtime::Builder::new_multi_thread().enable_all().build().unwrap();
    let app = router(AppState::default());
    let body = json!({ "shape": spec, "resolution": 512 }).to_string();
    group.bench_function("mesh 114k triangles: HTTP request to response body", |b| {
        b.iter(|| {
            runtime.block_on(async {
                let request = Request::post("/api/mesh").body(Body::from(body.clone())).unwrap();
                app.clone().oneshot(request).await.unwrap().into_body().collect().await.unwrap().to_bytes().len()
            })
        })
    });
    let superformula = Spec::parse(&json!({"kind": "superformula", "m": "7/6", "n1": 0.3, "n2": 0.3, "n3": 0.3})).unwrap();
    group.bench_function("nine variations of a superformula", |b| b.iter(|| variation::variations(&superformula, 1, 1.0, 9).unwrap()));
    let supershape = Spec::parse(&spec).unwrap();
    group.bench_function("nine variations of a 3D supershape", |b| b.iter(|| variation::variations(&supershape, 1, 1.0, 9).unwrap()));
    let spiral = json!({"shape": {"kind": "superformula", "m": "5", "n1": 2, "n2": 7, "n3": 7, "modulation": "archimedean", "growth": 0.5, "turns": 4}, "points": 2000}).to_string();
    group.bench_function("curve of 2000 points (4-turn spiral) through HTTP", |b| {
        b.iter(|| {
            runtime.block_on(async {
                let request = Request::post("/api/curve").body(Body::from(spiral.clone())).unwrap();
                app.clone().oneshot(request).await.unwrap().into_body().collect().await.unwrap().to_bytes().len()
            })
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

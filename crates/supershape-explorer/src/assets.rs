//! The page's files, compiled into the binary: the server answers only these paths, so
//! nothing on disk can be read through it.

use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use axum::Router;

/// (URL path, content type, bytes).
const ASSETS: &[(&str, &str, &[u8])] = &[
    ("/", "text/html; charset=utf-8", include_bytes!("../assets/index.html")),
    ("/app.js", "text/javascript; charset=utf-8", include_bytes!("../assets/app.js")),
    ("/style.css", "text/css; charset=utf-8", include_bytes!("../assets/style.css")),
    // three.js r187 and its OrbitControls, bundled and minified from npm by tools/explorer-web
    // (`npm run vendor`); its MIT licence beside it.
    ("/vendor/three.js", "text/javascript; charset=utf-8", include_bytes!("../assets/vendor/three.js")),
    ("/vendor/three-LICENSE.txt", "text/plain; charset=utf-8", include_bytes!("../assets/vendor/three-LICENSE.txt")),
];

pub(crate) fn routes() -> Router {
    ASSETS.iter().fold(Router::new(), |router, &(path, mime, bytes)| router.route(path, get(move || async move { asset(mime, bytes) })))
}

fn asset(mime: &'static str, bytes: &'static [u8]) -> Response {
    (StatusCode::OK, [(header::CONTENT_TYPE, mime), (header::CACHE_CONTROL, "no-cache")], bytes).into_response()
}

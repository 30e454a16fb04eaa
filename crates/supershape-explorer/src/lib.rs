//! The supershape **Shape Explorer**: a local web app over the `supershape` library. A designer
//! sets parameters and sees the shape at once, asks for nine variations near it, picks one, and
//! so on; every shape is kept as its code (in the page's URL and gallery).
//!
//! [`router`] is the whole app: the page's assets, compiled into the binary (nothing on disk is
//! ever served), and a JSON/binary API (all `POST` with a JSON body unless noted):
//!
//! | route | body | answer |
//! |---|---|---|
//! | `GET /api/schema` | | `{kinds, factor}`: every kind's parameters ([`spec::schema`], [`spec::factor_params`]) |
//! | `/api/mesh` | `{shape, resolution}` | binary mesh ([`mesh_bytes`]); headers `x-shape-code`, `x-server-ms` |
//! | `/api/curve` | `{shape, points}` | `{code, closed, points: [x0, y0, x1, …]}` |
//! | `/api/measures` | `{shape}` | the library's measure report (ARCHITECTURE.md §5 keys) |
//! | `/api/export` | `{shape, format, resolution}` | a GLB, STL, OBJ, PLY or SVG file |
//! | `/api/encode` | `{shape}` | `{code}` |
//! | `/api/export-parts` | `{parts, subtracted, format, resolution}` | `glb`: one node per part, or the carved solid's isosurface when parts are subtracted; `scene`: `{scene, code}` of their union (less the union of `subtracted`) |
//! | `/api/decode` | `{code}` | `{shape, code}`; for a set of parts as `export-parts` writes it, also `parts` and `subtracted` |
//! | `/api/variations` | `{shape, seed, strength}` | nine `{shape, code, changed}` near it |
//! | `/api/fit?name=F.ply[&parts=many]` | the file's bytes | `{points, fit, parts: [{shape, code, share}]}`: EMS on the cloud, or its abstraction into several superquadrics (then also `subtracted`, the parts removed from their union: hollows, bores) |
//! | `/api/fit-outline?name=F.csv[&cpoints=2…4 \| &spiral=logarithmic\|archimedean \| &rose=true]` | the file's bytes (.csv/.txt/.xy points, .svg, .png/.jpg silhouette) | `{points (x, y about the centre), shape, code, notes, fit: {m, fold, n1, n2, n3, b, scale, rotation_deg, centre, relative_residual, r_squared, outliers, cpoints, growth, turns, rose_k, points, seconds}}` (`cpoints`, `growth` and `turns`, `rose_k` null unless that model was asked for) |
//!
//! A `shape` is a [`Spec`]. Bounded: resolution ≤ [`MAX_RESOLUTION`], curve points ≤
//! [`MAX_CURVE_POINTS`], JSON bodies ≤ [`MAX_JSON_BODY`], uploads ≤ [`MAX_UPLOAD`], and at most
//! one computation per core at a time (others wait up to [`QUEUE_WAIT`], then get 503). Bad
//! input is a 400 with `{"error": "<one readable line>"}`. Bound to loopback, it answers only
//! requests that name this machine in `Host` (403 otherwise: no DNS rebinding).

#![warn(missing_docs)]

mod api;
mod assets;
pub mod spec;
pub mod variation;

pub use api::{mesh_bytes, MESH_MAGIC};
pub use spec::Spec;

use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use std::sync::Arc;
use std::time::Duration;
use tokio::sync::Semaphore;

/// Largest mesh resolution (segments around the longest ring): ≤ ≈ 260 k triangles.
pub const MAX_RESOLUTION: usize = 512;
/// Largest number of points of a curve.
pub const MAX_CURVE_POINTS: usize = 100_000;
/// Largest JSON request body, bytes.
pub const MAX_JSON_BODY: usize = 64 * 1024;
/// Largest point-cloud upload, bytes.
pub const MAX_UPLOAD: usize = 64 * 1024 * 1024;
/// How long a request waits for a free core before a 503.
pub const QUEUE_WAIT: Duration = Duration::from_secs(20);

/// Why a request failed; each maps to an HTTP status and a one-line message.
#[derive(Debug, thiserror::Error)]
pub enum ExplorerError {
    /// The request is malformed or asks for something out of range (400).
    #[error("{0}")]
    BadRequest(String),
    /// The library rejected a parameter or could not compute (400: it is the input's fault).
    #[error(transparent)]
    Shape(#[from] supershape::Error),
    /// An uploaded file could not be read (400).
    #[error(transparent)]
    File(#[from] supershape_io::IoError),
    /// Every core stayed busy for [`QUEUE_WAIT`] (503).
    #[error("the server is busy; try again")]
    Busy,
    /// A computation panicked or was cancelled (500) — a bug.
    #[error("internal error: {0}")]
    Internal(String),
}

impl ExplorerError {
    /// A [`ExplorerError::BadRequest`].
    pub fn bad(message: impl Into<String>) -> Self {
        ExplorerError::BadRequest(message.into())
    }

    /// The HTTP status.
    pub fn status(&self) -> StatusCode {
        match self {
            ExplorerError::BadRequest(_) | ExplorerError::Shape(_) | ExplorerError::File(_) => StatusCode::BAD_REQUEST,
            ExplorerError::Busy => StatusCode::SERVICE_UNAVAILABLE,
            ExplorerError::Internal(_) => StatusCode::INTERNAL_SERVER_ERROR,
        }
    }
}

impl IntoResponse for ExplorerError {
    fn into_response(self) -> Response {
        (self.status(), axum::Json(serde_json::json!({ "error": supershape::one_line(&self.to_string()) }))).into_response()
    }
}

/// Shared by every request: the permits for CPU work, and whether only this machine's names
/// are accepted as the `Host`.
#[derive(Clone)]
pub struct AppState {
    work: Arc<Semaphore>,
    loopback_only: bool,
}

impl AppState {
    /// At most `workers` computations at once (≥ 1); loopback `Host` names only.
    pub fn new(workers: usize) -> Self {
        AppState { work: Arc::new(Semaphore::new(workers.max(1))), loopback_only: true }
    }

    /// Whether requests must name this machine in `Host` (`localhost`, `127.0.0.1`, `[::1]`):
    /// on for a server bound to loopback, so that a web page elsewhere whose domain is made to
    /// resolve to 127.0.0.1 (DNS rebinding) cannot use the API. Requests without `Host` pass.
    pub fn with_loopback_only(mut self, on: bool) -> Self {
        self.loopback_only = on;
        self
    }

    /// Runs `job` on the blocking pool once a permit is free.
    async fn compute<T: Send + 'static>(
        &self,
        job: impl FnOnce() -> Result<T, ExplorerError> + Send + 'static,
    ) -> Result<T, ExplorerError> {
        let permit = tokio::time::timeout(QUEUE_WAIT, self.work.clone().acquire_owned())
            .await
            .map_err(|_| ExplorerError::Busy)?
            .map_err(|e| ExplorerError::Internal(e.to_string()))?;
        tokio::task::spawn_blocking(move || {
            let _permit = permit;
            job()
        })
        .await
        .map_err(|e| ExplorerError::Internal(e.to_string()))?
    }
}

impl Default for AppState {
    /// One worker per core.
    fn default() -> Self {
        AppState::new(std::thread::available_parallelism().map_or(2, usize::from))
    }
}

/// The app: page assets and API.
pub fn router(state: AppState) -> axum::Router {
    let app = api::routes(state.clone()).merge(assets::routes());
    if state.loopback_only {
        app.layer(axum::middleware::from_fn(refuse_other_hosts))
    } else {
        app
    }
}

async fn refuse_other_hosts(request: axum::extract::Request, next: axum::middleware::Next) -> Response {
    match request.headers().get(axum::http::header::HOST).map(|h| h.to_str().map(names_this_machine)) {
        Some(Ok(true)) | None => next.run(request).await,
        _ => {
            let message = "this explorer serves localhost only (start it with --host to serve other names)";
            (StatusCode::FORBIDDEN, axum::Json(serde_json::json!({ "error": message }))).into_response()
        }
    }
}

/// `localhost`, or a loopback address, with or without a port (`[::1]:8080`, `127.0.0.1`).
fn names_this_machine(host: &str) -> bool {
    let name = match host.strip_prefix('[') {
        Some(v6) => v6.split(']').next().unwrap_or(""),
        None => host.split(':').next().unwrap_or(""),
    };
    name.eq_ignore_ascii_case("localhost") || name.parse::<std::net::IpAddr>().is_ok_and(|ip| ip.is_loopback())
}

/// Serves the app on `listener` until Ctrl-C.
pub async fn serve(listener: tokio::net::TcpListener, state: AppState) -> std::io::Result<()> {
    axum::serve(listener, router(state))
        .with_graceful_shutdown(async {
            // If the signal cannot be installed, serve until killed.
            if tokio::signal::ctrl_c().await.is_err() {
                std::future::pending::<()>().await;
            }
        })
        .await
}

/// Binds `address` (port 0: any free port), calls `on_ready` with the bound address, then
/// serves on a runtime of its own until Ctrl-C. For callers that are not async (the CLI).
pub fn run(address: std::net::SocketAddr, on_ready: impl FnOnce(std::net::SocketAddr)) -> std::io::Result<()> {
    let runtime = tokio::runtime::Builder::new_multi_thread().enable_all().build()?;
    runtime.block_on(async {
        let listener = tokio::net::TcpListener::bind(address).await?;
        on_ready(listener.local_addr()?);
        serve(listener, AppState::default().with_loopback_only(address.ip().is_loopback())).await
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn host_names_of_this_machine() {
        for host in ["localhost", "localhost:8080", "LOCALHOST:1", "127.0.0.1", "127.0.0.1:8080", "127.8.0.1:80", "[::1]", "[::1]:8080"] {
            assert!(names_this_machine(host), "{host}");
        }
        for host in ["evil.example", "evil.example:8080", "localhost.evil.example", "10.0.0.1:8080", "[fe80::1]:80", "", ":8080"] {
            assert!(!names_this_machine(host), "{host}");
        }
    }

    #[tokio::test]
    async fn work_beyond_the_cores_waits_then_gets_busy() {
        let state = AppState::new(1);
        let held = state.work.clone().acquire_owned().await.unwrap();
        let started = std::time::Instant::now();
        let waited = tokio::time::timeout(Duration::from_millis(200), state.compute(|| Ok(()))).await;
        assert!(waited.is_err(), "a second job must wait while the only permit is held");
        drop(held);
        state.compute(|| Ok(())).await.expect("runs once the permit is free");
        assert!(started.elapsed() >= Duration::from_millis(200));
        assert_eq!(ExplorerError::Busy.status(), StatusCode::SERVICE_UNAVAILABLE);
    }
}

//! The HTTP layer: one page (its assets built into the binary) and a JSON API whose
//! handlers decode the request, run the [`Studio`]'s work off the async threads and
//! encode the answer. Every error is a JSON `{"error": "one line"}`; the server stays up.

use crate::error::{echoed, StudioError};
use crate::workshop::{Studio, MAX_UPLOAD_BYTES};
use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::extract::{DefaultBodyLimit, Path, Request, State};
use axum::http::{header, HeaderValue, Method, StatusCode, Uri};
use axum::middleware::{self, Next};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::{Json, Router};
use serde::de::DeserializeOwned;
use serde::Serialize;
use std::future::Future;
use std::net::SocketAddr;
use std::sync::Arc;

const INDEX_HTML: &str = include_str!("../assets/index.html");
const STUDIO_JS: &str = include_str!("../assets/studio.js");
const STUDIO_CSS: &str = include_str!("../assets/studio.css");

/// The largest request body: an upload's text escaped as JSON, with room to spare.
pub const MAX_BODY_BYTES: usize = MAX_UPLOAD_BYTES * 2;

/// The studio's routes over `studio`.
pub fn router(studio: Arc<Studio>) -> Router {
    Router::new()
        .route(
            "/",
            get(|| async { asset(INDEX_HTML, "text/html; charset=utf-8") }),
        )
        .route(
            "/studio.js",
            get(|| async { asset(STUDIO_JS, "text/javascript; charset=utf-8") }),
        )
        .route(
            "/studio.css",
            get(|| async { asset(STUDIO_CSS, "text/css; charset=utf-8") }),
        )
        .route("/api/overview", get(overview))
        .route("/api/piece", post(piece))
        .route("/api/upload", post(upload))
        .route("/api/vary", post(vary))
        .route("/api/shuffle", post(shuffle))
        .route("/api/smooth", post(smooth))
        .route("/api/tween", post(tween))
        .route("/api/export/{result}/{kind}", get(export))
        .fallback(|| async {
            StudioError::NotFound("no such page or API call".into()).into_response()
        })
        .method_not_allowed_fallback(method_not_allowed)
        .layer(DefaultBodyLimit::max(MAX_BODY_BYTES))
        .layer(middleware::from_fn(guard))
        .with_state(studio)
}

/// A call made with the wrong method: 405 with the one-line JSON error (axum adds the
/// `Allow` header naming the right one).
async fn method_not_allowed(method: Method, uri: Uri) -> Response {
    let body = serde_json::json!({
        "error": format!("{method} {}: this call takes another method (the Allow header)", uri.path())
    });
    (StatusCode::METHOD_NOT_ALLOWED, Json(body)).into_response()
}

fn asset(text: &'static str, content_type: &'static str) -> Response {
    ([(header::CONTENT_TYPE, content_type)], text).into_response()
}

/// A POST handler: the JSON body as `$request`, answered by `Studio::$method`.
macro_rules! json_call {
    ($name:ident, $request:ty, $method:ident) => {
        async fn $name(state: State<Arc<Studio>>, body: Result<Bytes, BytesRejection>) -> Response {
            call(state, body, |studio: &Studio, request: $request| {
                studio.$method(&request)
            })
            .await
        }
    };
}

json_call!(piece, crate::PieceRequest, load_piece);
json_call!(upload, crate::UploadRequest, upload);
json_call!(vary, crate::VaryRequest, vary);
json_call!(shuffle, crate::ShuffleRequest, shuffle);
json_call!(smooth, crate::SmoothRequest, smooth);
json_call!(tween, crate::TweenRequestBody, tween);

async fn overview(State(studio): State<Arc<Studio>>) -> Response {
    match tokio::task::spawn_blocking(move || studio.overview()).await {
        Ok(answer) => Json(answer).into_response(),
        Err(error) => internal(error),
    }
}

/// Decodes a JSON body, runs `work` on a blocking thread, encodes the answer.
async fn call<Q, A>(
    State(studio): State<Arc<Studio>>,
    body: Result<Bytes, BytesRejection>,
    work: fn(&Studio, Q) -> crate::error::Result<A>,
) -> Response
where
    Q: DeserializeOwned + Send + 'static,
    A: Serialize + Send + 'static,
{
    let body = match body {
        Ok(body) => body,
        Err(rejection) if rejection.status() == StatusCode::PAYLOAD_TOO_LARGE => {
            return StudioError::TooLarge(format!(
                "request body: expected at most {MAX_BODY_BYTES} bytes"
            ))
            .into_response()
        }
        Err(rejection) => {
            return StudioError::BadRequest(format!("request body: {}", rejection.body_text()))
                .into_response()
        }
    };
    let mut decoder = serde_json::Deserializer::from_slice(&body);
    let request: Q = match serde_path_to_error::deserialize(&mut decoder) {
        Ok(request) => request,
        Err(error) => {
            return StudioError::BadRequest(format!(
                "request body: expected the call's JSON: {}",
                readable_decoding_error(&error)
            ))
            .into_response()
        }
    };
    match tokio::task::spawn_blocking(move || work(&studio, request)).await {
        Ok(Ok(answer)) => Json(answer).into_response(),
        Ok(Err(error)) => error.into_response(),
        Err(error) => internal(error),
    }
}

async fn export(
    State(studio): State<Arc<Studio>>,
    Path((result, kind)): Path<(String, String)>,
) -> Response {
    match tokio::task::spawn_blocking(move || studio.export(&result, &kind)).await {
        Ok(Ok(export)) => {
            let disposition = format!(
                "attachment; filename=\"{}\"",
                export.file_name.replace('"', "_")
            );
            let mut response =
                ([(header::CONTENT_TYPE, export.content_type)], export.bytes).into_response();
            if let Ok(value) = HeaderValue::from_str(&disposition) {
                response
                    .headers_mut()
                    .insert(header::CONTENT_DISPOSITION, value);
            }
            response
        }
        Ok(Err(error)) => error.into_response(),
        Err(error) => internal(error),
    }
}

/// A failure of the work itself (a panic caught by tokio): reported, the server goes on.
fn internal(error: tokio::task::JoinError) -> Response {
    let body = serde_json::json!({ "error": format!("internal error: {error}") });
    (StatusCode::INTERNAL_SERVER_ERROR, Json(body)).into_response()
}

/// Refuses requests whose `Host` names another machine (a web page elsewhere cannot
/// reach a loopback studio through a rebound DNS name), and bodies announced beyond
/// the limit.
async fn guard(request: Request, next: Next) -> Response {
    let host = request
        .headers()
        .get(header::HOST)
        .and_then(|h| h.to_str().ok())
        .unwrap_or("");
    if !host_is_allowed(host) {
        return StudioError::Refused(format!(
            "Host {}: refused; the studio answers requests addressed to this machine",
            echoed(host)
        ))
        .into_response();
    }
    if request.method() == axum::http::Method::POST {
        if let Some(refusal) = cross_site_refusal(&request, host) {
            return refusal.into_response();
        }
    }
    // A body announced beyond the limit is refused before any of it is read.
    let announced = request
        .headers()
        .get(header::CONTENT_LENGTH)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.parse::<u64>().ok());
    if announced.is_some_and(|length| length > MAX_BODY_BYTES as u64) {
        return StudioError::TooLarge(format!(
            "request body: {} bytes announced, expected at most {MAX_BODY_BYTES}",
            announced.unwrap_or_default()
        ))
        .into_response();
    }
    next.run(request).await
}

/// Why a call (a POST) may have come from a page on another site, if it may: an
/// `Origin` other than the studio's own address, or a body that is not JSON. A page
/// elsewhere can post a form or plain text to a loopback address without the browser
/// asking first, and so start heavy work here; a JSON post needs the browser's
/// preflight, which the studio never grants, and carries the page's origin.
fn cross_site_refusal(request: &Request, host: &str) -> Option<StudioError> {
    let text = |name| {
        request
            .headers()
            .get(name)
            .map(|h| h.to_str().unwrap_or("(not text)"))
    };
    if let Some(origin) = text(header::ORIGIN) {
        let origin_host = origin.split_once("://").map_or("", |(_, rest)| rest);
        if !origin_host.eq_ignore_ascii_case(host) {
            return Some(StudioError::Refused(format!(
                "Origin {}: refused; the studio answers its own page, at {}",
                echoed(origin),
                echoed(host)
            )));
        }
    }
    let content_type = text(header::CONTENT_TYPE).unwrap_or("");
    let is_json = content_type
        .split(';')
        .next()
        .is_some_and(|t| t.trim().eq_ignore_ascii_case("application/json"));
    (!is_json).then(|| {
        StudioError::BadRequest(format!(
            "Content-Type {}: expected application/json",
            if content_type.is_empty() {
                "(none)".to_string()
            } else {
                echoed(content_type)
            }
        ))
    })
}

fn host_is_allowed(host: &str) -> bool {
    let name = match host.rsplit_once(':') {
        Some((name, port)) if port.chars().all(|c| c.is_ascii_digit()) => name,
        _ => host,
    };
    let name = name.trim_start_matches('[').trim_end_matches(']');
    if name.eq_ignore_ascii_case("localhost") {
        return true;
    }
    // Any literal address is accepted: a rebound DNS name is what this guards against.
    name.parse::<std::net::IpAddr>().is_ok()
}

/// Serves `studio` on `listener` until `shutdown` completes.
pub async fn serve(
    studio: Arc<Studio>,
    listener: tokio::net::TcpListener,
    shutdown: impl Future<Output = ()> + Send + 'static,
) -> std::io::Result<()> {
    axum::serve(listener, router(studio))
        .with_graceful_shutdown(shutdown)
        .await
}

/// Binds `addr`, calls `ready` with the bound address, and serves until Ctrl-C.
pub fn run_until_ctrl_c(
    studio: Studio,
    addr: SocketAddr,
    ready: impl FnOnce(SocketAddr),
) -> std::io::Result<()> {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?;
    runtime.block_on(async move {
        let listener = tokio::net::TcpListener::bind(addr).await?;
        // The handler is installed before the URL is printed, so that a Ctrl-C sent as
        // soon as the URL is seen stops the server cleanly instead of killing it.
        #[cfg(unix)]
        let mut interrupt =
            tokio::signal::unix::signal(tokio::signal::unix::SignalKind::interrupt())?;
        ready(listener.local_addr()?);
        serve(Arc::new(studio), listener, async move {
            #[cfg(unix)]
            interrupt.recv().await;
            // If the signal cannot be watched the server still stops with the process.
            #[cfg(not(unix))]
            let _ = tokio::signal::ctrl_c().await;
        })
        .await
    })
}

/// A decoding error as a person reads it: the field it is at (`length: ...`) and
/// Rust's number types named as the numbers they take.
fn readable_decoding_error(error: &serde_path_to_error::Error<serde_json::Error>) -> String {
    let inner = error
        .inner()
        .to_string()
        .replace("expected usize", "expected a whole number, 0 or more")
        .replace("expected u64", "expected a whole number, 0 or more")
        .replace("expected f64", "expected a number");
    match error.path().to_string().as_str() {
        "." | "" => inner,
        path => format!("{path}: {inner}"),
    }
}

#[cfg(test)]
mod tests {
    use super::host_is_allowed;

    #[test]
    fn hosts_of_this_machine_are_allowed_and_names_elsewhere_are_not() {
        for host in [
            "127.0.0.1:8000",
            "localhost:8000",
            "[::1]:8000",
            "localhost",
            "192.168.1.4:80",
        ] {
            assert!(host_is_allowed(host), "{host}");
        }
        for host in ["evil.example:8000", "", "127.0.0.1.evil.example"] {
            assert!(!host_is_allowed(host), "{host}");
        }
    }
}

//! The HTTP side of the API: each route's handler over the answers in
//! [`super::api`], run off the async threads, behind the rate limit.

use super::api::{build_answer, files, load, prediction, sweep, ApiError, Settings, State};
use super::limit::Limiter;
use super::{assets, MAX_BODY_BYTES};
use axum::extract::{ConnectInfo, DefaultBodyLimit, Path, RawQuery, Request, State as AxState};
use axum::http::{header, StatusCode};
use axum::middleware::{self, Next};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::{Json, Router};
use serde_json::{json, Value};
use std::net::SocketAddr;
use std::sync::Arc;

type Shared = Arc<State>;

async fn blocking<T: Send + 'static>(
    f: impl FnOnce() -> Result<T, ApiError> + Send + 'static,
) -> Result<T, ApiError> {
    tokio::task::spawn_blocking(f).await.map_err(|_| ApiError {
        status: StatusCode::INTERNAL_SERVER_ERROR,
        message: "the request failed inside the server".into(),
        key: None,
    })?
}

fn body(
    b: Result<Json<Settings>, axum::extract::rejection::JsonRejection>,
) -> Result<Settings, ApiError> {
    b.map(|Json(s)| s).map_err(|e| ApiError {
        status: e.status(),
        message: e.body_text(),
        key: None,
    })
}

async fn api_build(
    AxState(st): AxState<Shared>,
    b: Result<Json<Settings>, axum::extract::rejection::JsonRejection>,
) -> Result<Json<Value>, ApiError> {
    let s = body(b)?;
    blocking(move || Ok(Json(build_answer(&load(&st, &s)?)))).await
}

async fn api_predict(
    AxState(st): AxState<Shared>,
    b: Result<Json<Settings>, axum::extract::rejection::JsonRejection>,
) -> Result<Json<Value>, ApiError> {
    let s = body(b)?;
    blocking(move || Ok(Json(prediction(&load(&st, &s)?.built)))).await
}

async fn api_sweep(
    AxState(st): AxState<Shared>,
    b: Result<Json<Settings>, axum::extract::rejection::JsonRejection>,
) -> Result<Json<Value>, ApiError> {
    let s = body(b)?;
    blocking(move || Ok(Json(sweep(&load(&st, &s)?, &s)?))).await
}

async fn api_templates(AxState(st): AxState<Shared>) -> Json<Value> {
    Json(json!({
        "templates": st.template_names(),
        "profiles": crate::fab::profile::BUILT_IN,
        "dxf_versions": ["r2000", "r12"],
    }))
}

async fn api_schema(
    AxState(st): AxState<Shared>,
    RawQuery(q): RawQuery,
) -> Result<Json<Value>, ApiError> {
    let s = Settings::from_query(q.as_deref().unwrap_or(""))?;
    let source = st.source(s.template.as_deref())?;
    let name = s.template.clone().unwrap_or_default();
    blocking(move || Ok(Json((*st.schema(&name, &source)?).clone()))).await
}

async fn api_files(
    AxState(st): AxState<Shared>,
    Path(file): Path<String>,
    RawQuery(q): RawQuery,
) -> Result<Response, ApiError> {
    let s = Settings::from_query(q.as_deref().unwrap_or(""))?;
    blocking(move || {
        let l = load(&st, &s)?;
        let all = files(&l)?;
        let (name, bytes) = all.into_iter().find(|(n, _)| *n == file).ok_or_else(|| ApiError {
            status: StatusCode::NOT_FOUND,
            message: format!(
                "no file {:?} in this build; expected {}.EXT with EXT one of svg, dxf, fold, json, png, obj, md",
                file.chars().take(80).collect::<String>(),
                l.built.design.design.name
            ),
            key: None,
        })?;
        let ext = name.rsplit('.').next().unwrap_or("");
        let mime = match ext {
            "svg" => "image/svg+xml",
            "png" => "image/png",
            "json" | "fold" => "application/json",
            "md" => "text/markdown; charset=utf-8",
            _ => "application/octet-stream",
        };
        Ok((
            [
                (header::CONTENT_TYPE, mime.to_string()),
                (
                    header::CONTENT_DISPOSITION,
                    format!("attachment; filename=\"{name}\""),
                ),
            ],
            bytes,
        )
            .into_response())
    })
    .await
}

fn asset(mime: &'static str, text: &'static str) -> Response {
    (
        [
            (header::CONTENT_TYPE, mime),
            (header::CACHE_CONTROL, "no-cache"),
        ],
        text,
    )
        .into_response()
}

async fn not_found() -> ApiError {
    ApiError {
        status: StatusCode::NOT_FOUND,
        message: "no such page; the editor is at /".into(),
        key: None,
    }
}

async fn rate_limit(
    AxState(limiter): AxState<Arc<Limiter>>,
    ConnectInfo(peer): ConnectInfo<SocketAddr>,
    req: Request,
    next: Next,
) -> Response {
    if limiter.allow(peer.ip()) {
        next.run(req).await
    } else {
        ApiError {
            status: StatusCode::TOO_MANY_REQUESTS,
            message: "too many requests; slow down".into(),
            key: None,
        }
        .into_response()
    }
}

/// The routes: the page at `/`, the API under `/api/`.
pub(super) fn router(state: Shared, limiter: Arc<Limiter>) -> Router {
    let api = Router::new()
        .route("/templates", get(api_templates))
        .route("/schema", get(api_schema))
        .route("/build", post(api_build))
        .route("/predict", post(api_predict))
        .route("/sweep", post(api_sweep))
        .route("/files/{file}", get(api_files))
        .fallback(not_found)
        .layer(middleware::from_fn_with_state(limiter, rate_limit))
        .layer(DefaultBodyLimit::max(MAX_BODY_BYTES));
    Router::new()
        .route(
            "/",
            get(|| async { asset("text/html; charset=utf-8", assets::INDEX_HTML) }),
        )
        .route(
            "/style.css",
            get(|| async { asset("text/css; charset=utf-8", assets::STYLE_CSS) }),
        )
        .route(
            "/app.js",
            get(|| async { asset("text/javascript; charset=utf-8", assets::APP_JS) }),
        )
        .nest("/api", api)
        .fallback(not_found)
        .with_state(state)
}

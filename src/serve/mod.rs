//! `cutfold serve`: a local web page to edit a design and see its sheet,
//! prediction, period curve and folded shape change as values change, with
//! a small JSON API under it (see `docs/serve.md`).
//!
//! The page (HTML, CSS, JavaScript) and the built-in templates are embedded
//! in the library ([`assets`]); the server reads no file. Every value is
//! validated by [`crate::input::load_with`] exactly as `--set` values are,
//! and every error is the command line's message. The server never prints:
//! the caller says where it listens.

pub mod api;
pub mod assets;
mod limit;
mod routes;
pub mod schema;

use std::net::{Ipv4Addr, SocketAddr, TcpListener};
use std::sync::Arc;
use thiserror::Error;

/// Largest request body, bytes (a design's overrides fit in a few KiB).
pub const MAX_BODY_BYTES: usize = 64 * 1024;
/// Default port.
pub const DEFAULT_PORT: u16 = 8080;

/// Why the server cannot start.
#[derive(Debug, Error)]
pub enum ServeError {
    /// Another program listens on the port.
    #[error("{addr}: the port is already in use; pick another with --port N (0: any free port)")]
    PortTaken {
        /// Address asked for.
        addr: SocketAddr,
    },
    /// The address cannot be bound for another reason.
    #[error("{addr}: cannot listen: {source}")]
    Bind {
        /// Address asked for.
        addr: SocketAddr,
        /// Underlying error.
        source: std::io::Error,
    },
    /// The server stopped with an error.
    #[error("the server stopped: {0}")]
    Run(std::io::Error),
}

/// How the server runs.
#[derive(Clone, Debug)]
pub struct Options {
    /// Address to listen on (default 127.0.0.1:8080; port 0 picks a free
    /// one).
    pub addr: SocketAddr,
    /// A template given on the command line, shown first in the picker
    /// (read once at start; never re-read from disk).
    pub extra: Option<crate::input::Source>,
    /// Requests per second each client address may make to the API,
    /// sustained.
    pub rate_per_s: f64,
    /// Requests a client may make at once before the rate applies.
    pub burst: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            addr: SocketAddr::from((Ipv4Addr::LOCALHOST, DEFAULT_PORT)),
            extra: None,
            rate_per_s: 200.0,
            burst: 400.0,
        }
    }
}

/// A bound server, not yet serving.
pub struct Server {
    listener: TcpListener,
    state: Arc<api::State>,
    opts: Options,
}

/// Binds the address; a port in use is [`ServeError::PortTaken`].
pub fn bind(opts: Options) -> Result<Server, ServeError> {
    let listener = TcpListener::bind(opts.addr).map_err(|source| {
        if source.kind() == std::io::ErrorKind::AddrInUse {
            ServeError::PortTaken { addr: opts.addr }
        } else {
            ServeError::Bind {
                addr: opts.addr,
                source,
            }
        }
    })?;
    let bind_err = |source| ServeError::Bind {
        addr: opts.addr,
        source,
    };
    listener.set_nonblocking(true).map_err(bind_err)?;
    let state = Arc::new(api::State::new(opts.extra.clone()));
    Ok(Server {
        listener,
        state,
        opts,
    })
}

impl Server {
    /// The address it listens on (with the port chosen when 0 was asked).
    #[must_use]
    pub fn local_addr(&self) -> SocketAddr {
        self.listener.local_addr().unwrap_or(self.opts.addr)
    }

    /// The page's address, e.g. `http://127.0.0.1:8080/`.
    #[must_use]
    pub fn url(&self) -> String {
        format!("http://{}/", self.local_addr())
    }

    /// Serves until the process ends (blocks; runs its own runtime).
    pub fn run(self) -> Result<(), ServeError> {
        let rt = tokio::runtime::Builder::new_multi_thread()
            .enable_all()
            .build()
            .map_err(ServeError::Run)?;
        rt.block_on(self.serve())
    }

    /// Serves on the current tokio runtime.
    pub async fn serve(self) -> Result<(), ServeError> {
        let listener = tokio::net::TcpListener::from_std(self.listener).map_err(ServeError::Run)?;
        let limiter = Arc::new(limit::Limiter::new(self.opts.rate_per_s, self.opts.burst));
        let app = routes::router(self.state, limiter);
        axum::serve(
            listener,
            app.into_make_service_with_connect_info::<SocketAddr>(),
        )
        .await
        .map_err(ServeError::Run)
    }

    /// Serves on a background thread (for tests and design scripts);
    /// returns the page's address. The server runs until the process ends.
    #[must_use]
    pub fn spawn(self) -> String {
        let url = self.url();
        std::thread::spawn(move || {
            let _ = self.run();
        });
        url
    }
}

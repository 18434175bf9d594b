//! `cutfold serve`: the live editor in the browser (the server is
//! [`cutfold::serve`]).

use super::args::ServeArgs;
use super::{exit, Fail};
use cutfold::input::Source;
use cutfold::serve;
use std::net::SocketAddr;

/// Binds, prints the address, opens a browser if asked, and serves.
pub fn run(args: &ServeArgs) -> Result<u8, Fail> {
    let extra = match &args.template {
        Some(path) => {
            let s = Source::from_file(path).map_err(Fail::input)?;
            // Refuse a template that does not load now rather than on
            // every request.
            cutfold::input::load(&s, &[]).map_err(Fail::input)?;
            Some(s)
        }
        None => None,
    };
    let opts = serve::Options {
        addr: SocketAddr::new(args.host, args.port),
        extra,
        ..Default::default()
    };
    let server = serve::bind(opts).map_err(Fail::input)?;
    let url = server.url();
    println!("cutfold serve: open {url} (Ctrl-C stops)");
    if args.open {
        open(&url);
    }
    server.run().map_err(Fail::design)?;
    Ok(exit::OK)
}

/// Asks the desktop to open `url`; says so when it cannot.
fn open(url: &str) {
    let cmd = if cfg!(target_os = "macos") {
        "open"
    } else if cfg!(windows) {
        "explorer"
    } else {
        "xdg-open"
    };
    if std::process::Command::new(cmd).arg(url).spawn().is_err() {
        eprintln!("note: could not run {cmd}; open {url} yourself");
    }
}

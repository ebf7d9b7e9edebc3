//! `choreo studio`: opens the corpus, serves the page, prints its URL, stops on Ctrl-C.

use crate::cli::{StudioArgs, DEFAULT_STUDIO_CORPUS};
use anyhow::{bail, Context, Result};
use choreo_studio::http::run_until_ctrl_c;
use choreo_studio::{Studio, StudioConfig};

pub fn run(args: &StudioArgs) -> Result<()> {
    let addr = args.port.map_or(args.addr, |port| {
        std::net::SocketAddr::from((std::net::Ipv4Addr::LOCALHOST, port))
    });
    if !addr.ip().is_loopback() {
        eprintln!(
            "choreo: warning: {addr} is not a loopback address; anyone who can reach it can use the studio and read the corpus"
        );
    }
    let default = std::path::Path::new(DEFAULT_STUDIO_CORPUS);
    if args.corpus == [default] && !default.exists() {
        let here = std::env::current_dir().unwrap_or_default();
        bail!(
            "cannot open the studio's corpus: {}: no such folder; the default corpus is looked for relative to the current folder ({}): run choreo studio from the repository, or pass --corpus MODEL|FILES|DIRS",
            default.display(),
            here.display()
        );
    }
    let studio = Studio::open(StudioConfig {
        corpus: args.corpus.clone(),
        load: crate::load_options(&args.amc),
    })
    .context("cannot open the studio's corpus")?;
    run_until_ctrl_c(studio, addr, |addr| {
        let url = format!("http://{addr}/");
        println!("choreo studio: {url} (Ctrl-C stops it)");
        if args.open {
            open_in_browser(&url);
        }
    })
    .with_context(|| format!("cannot serve on {addr}"))?;
    println!("choreo studio: stopped");
    Ok(())
}

/// Asks the desktop to open `url`; says so when it cannot (the URL is printed anyway).
fn open_in_browser(url: &str) {
    let opened = std::process::Command::new("xdg-open")
        .arg(url)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn();
    if opened.is_err() {
        eprintln!("choreo: warning: cannot open a browser (xdg-open); open {url} yourself");
    }
}

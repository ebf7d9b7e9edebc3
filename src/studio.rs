//! `choreo studio`: opens the corpus, serves the page, prints its URL, stops on Ctrl-C.

use crate::cli::{StudioArgs, DEFAULT_STUDIO_CORPUS};
use anyhow::{Context, Result};
use choreo_studio::http::run_until_ctrl_c;
use choreo_studio::{Studio, StudioConfig};
use std::path::{Path, PathBuf};

pub fn run(args: &StudioArgs) -> Result<()> {
    let addr = args.port.map_or(args.addr, |port| {
        std::net::SocketAddr::from((std::net::Ipv4Addr::LOCALHOST, port))
    });
    if !addr.ip().is_loopback() {
        eprintln!(
            "choreo: warning: {addr} is not a loopback address; anyone who can reach it can use the studio and read the corpus"
        );
    }
    let corpus = corpus_or_built_in(&args.corpus)?;
    let studio = Studio::open(StudioConfig {
        corpus,
        load: crate::load_options(&args.amc),
    })
    .context("cannot open the studio's corpus")?;
    run_until_ctrl_c(studio, addr, |addr| {
        let url = format!("http://{addr}/");
        say!("choreo studio: {url} (Ctrl-C stops it)");
        if args.open {
            open_in_browser(&url);
        }
    })
    .with_context(|| format!("cannot serve on {addr}"))?;
    say!("choreo studio: stopped");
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

/// The corpus given; or, when none was given and the current folder has no
/// `corpus/ballet/bvh` (choreo run from elsewhere, or installed), the built-in ballet
/// corpus written into a cache folder (each file rewritten only when its text differs),
/// so that the page opens from any folder as `choreo demo` runs from any folder.
fn corpus_or_built_in(given: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let default = Path::new(DEFAULT_STUDIO_CORPUS);
    if given != [default] || default.exists() {
        return Ok(given.to_vec());
    }
    let folder = built_in_corpus_cache();
    for file in crate::demo::built_in_ballet_files()? {
        let path = folder.join(&file.file_name);
        if std::fs::read(&path).ok().as_deref() != Some(file.text.as_bytes()) {
            crate::output::write_atomically_quietly(&path, file.text.as_bytes()).with_context(
                || "cannot write the built-in ballet corpus (pass --corpus MODEL|FILES|DIRS)",
            )?;
        }
    }
    let here = std::env::current_dir().unwrap_or_default();
    say!(
        "choreo studio: no {} in the current folder ({}); the built-in ballet corpus, written to {}",
        default.display(),
        here.display(),
        folder.display()
    );
    Ok(vec![folder])
}

/// `$XDG_CACHE_HOME/choreo/VERSION/ballet/bvh` (else under `~/.cache`, else the
/// temporary folder): one folder per version, whose corpus may differ.
fn built_in_corpus_cache() -> PathBuf {
    let cache = std::env::var_os("XDG_CACHE_HOME")
        .filter(|v| !v.is_empty())
        .map(PathBuf::from)
        .or_else(|| {
            std::env::var_os("HOME")
                .filter(|v| !v.is_empty())
                .map(|home| PathBuf::from(home).join(".cache"))
        })
        .unwrap_or_else(std::env::temp_dir);
    cache
        .join("choreo")
        .join(env!("CARGO_PKG_VERSION"))
        .join("ballet")
        .join("bvh")
}

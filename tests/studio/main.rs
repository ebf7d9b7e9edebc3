//! `choreo studio` as a person uses it: the binary started on an ephemeral loopback
//! port, stopped by Ctrl-C, and driven in headless Chromium over WebDriver.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn repository() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A corpus piece as another rig would export it: a still thumb joint under each wrist,
/// a skeleton of 24 joints that `choreo splice` (and the studio's timeline) reduce to the
/// 22 main joints. The shared recordings' other skeletons (CMU, Bandai Namco) differ
/// from the authored corpus's main joints or rest pose, which splice refuses.
fn on_another_skeleton(piece: &str, folder: &Path) -> PathBuf {
    use choreo_motion::Joint;
    let source = repository().join("corpus/ballet/bvh").join(piece);
    let mut clip = choreo_motion::bvh::read_bvh(&source).unwrap();
    let mut joints = clip.skeleton.joints().to_vec();
    for wrist in ["l_wrist", "r_wrist"] {
        let parent = clip.skeleton.index_of(wrist).unwrap();
        let mut thumb: Joint = joints[parent].clone();
        thumb.name = wrist.replace("wrist", "thumb");
        thumb.parent = Some(parent);
        thumb.offset = joints[parent]
            .end_site
            .unwrap_or(glam::DVec3::new(0.0, -0.05, 0.0))
            * 0.5;
        thumb.end_site = Some(thumb.offset);
        joints.push(thumb);
    }
    clip.skeleton = choreo_motion::Skeleton::new(joints).unwrap();
    for pose in &mut clip.poses {
        pose.rotations.extend([glam::DQuat::IDENTITY; 2]);
        if !pose.translations.is_empty() {
            pose.translations.extend([glam::DVec3::ZERO; 2]);
        }
    }
    let path = folder.join(format!("other_rig_{piece}"));
    std::fs::write(&path, choreo_motion::bvh::write_bvh(&clip)).unwrap();
    path
}

/// A corpus piece danced while travelling: its root carried steadily along the floor by
/// four body heights over the piece, as a walk or a run of jetes crosses the stage.
fn travelling(piece: &str, folder: &Path) -> PathBuf {
    let source = repository().join("corpus/ballet/bvh").join(piece);
    let mut clip = choreo_motion::bvh::read_bvh(&source).unwrap();
    let travel = 4.0 * clip.body_size() / clip.frames() as f64;
    for (k, pose) in clip.poses.iter_mut().enumerate() {
        pose.root_position.x += travel * k as f64;
    }
    let path = folder.join(format!("travelling_{piece}"));
    std::fs::write(&path, choreo_motion::bvh::write_bvh(&clip)).unwrap();
    path
}

/// A running `choreo studio`, killed if a test fails before stopping it.
struct Server {
    child: Child,
    url: String,
    stdout: BufReader<std::process::ChildStdout>,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// `choreo studio` on the authored corpus, listening where `listen` says (`--addr
/// IP:PORT` or `--port PORT`).
fn start_studio(listen: [&str; 2]) -> (Server, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_choreo"))
        .args(["studio", "--corpus", "corpus/ballet/bvh"])
        .args(listen)
        .current_dir(repository())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("choreo studio starts");
    let mut stdout = BufReader::new(child.stdout.take().unwrap());
    let mut line = String::new();
    stdout.read_line(&mut line).unwrap();
    let url = line
        .split_whitespace()
        .find(|w| w.starts_with("http://"))
        .unwrap_or_else(|| panic!("expected the URL on the first line, got {line:?}"))
        .to_string();
    let mut stderr = String::new();
    if listen[1].starts_with("0.0.0.0") {
        // The warning comes before the URL; read what is there.
        let mut err = child.stderr.take().unwrap();
        let mut buffer = [0u8; 4096];
        let n = err.read(&mut buffer).unwrap_or(0);
        stderr = String::from_utf8_lossy(&buffer[..n]).into_owned();
    }
    (Server { child, url, stdout }, stderr)
}

/// GET over plain HTTP/1.1: (status, body).
fn http_get(url: &str) -> (u16, Vec<u8>) {
    let rest = url.strip_prefix("http://").unwrap();
    let (host, path) = rest.split_at(rest.find('/').unwrap_or(rest.len()));
    let path = if path.is_empty() { "/" } else { path };
    let mut stream = TcpStream::connect(host).unwrap();
    write!(
        stream,
        "GET {path} HTTP/1.1\r\nHost: {host}\r\nConnection: close\r\n\r\n"
    )
    .unwrap();
    let mut raw = Vec::new();
    stream.read_to_end(&mut raw).unwrap();
    let split = raw.windows(4).position(|w| w == b"\r\n\r\n").unwrap();
    let head = String::from_utf8_lossy(&raw[..split]).into_owned();
    let status = head.split(' ').nth(1).unwrap().parse().unwrap();
    (status, raw[split + 4..].to_vec())
}

fn interrupt(child: &Child) {
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
}

fn wait_for_exit(child: &mut Child, limit: Duration) -> std::process::ExitStatus {
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            return status;
        }
        assert!(
            start.elapsed() < limit,
            "the studio did not stop within {limit:?}"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn the_studio_prints_its_loopback_url_serves_and_stops_cleanly_on_ctrl_c() {
    // `--port` alone listens on loopback (port 0: a free one).
    let (mut server, _) = start_studio(["--port", "0"]);
    assert!(
        server.url.starts_with("http://127.0.0.1:"),
        "{}",
        server.url
    );
    let (status, body) = http_get(&format!("{}api/overview", server.url));
    assert_eq!(status, 200);
    assert!(String::from_utf8_lossy(&body).contains("01_plies_first.bvh"));
    interrupt(&server.child);
    let status = wait_for_exit(&mut server.child, Duration::from_secs(10));
    assert!(status.success(), "Ctrl-C is a clean stop: {status}");
    let mut rest = String::new();
    server.stdout.read_to_string(&mut rest).unwrap();
    assert!(rest.contains("choreo studio: stopped"), "{rest}");
}

/// POST of a JSON body over plain HTTP/1.1, as the page sends it: the answer's JSON.
fn http_post_json(url: &str, path: &str, body: &serde_json::Value) -> serde_json::Value {
    let host = url.strip_prefix("http://").unwrap().trim_end_matches('/');
    let body = body.to_string();
    let mut stream = TcpStream::connect(host).unwrap();
    write!(
        stream,
        "POST {path} HTTP/1.1\r\nHost: {host}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
        body.len()
    )
    .unwrap();
    let mut raw = Vec::new();
    stream.read_to_end(&mut raw).unwrap();
    let split = raw.windows(4).position(|w| w == b"\r\n\r\n").unwrap();
    let answer: serde_json::Value = serde_json::from_slice(&raw[split + 4..]).unwrap();
    assert!(answer.get("error").is_none(), "{path}: {answer}");
    answer
}

#[test]
fn the_commands_the_studio_echoes_write_the_files_it_exports() {
    // The studio on the authored corpus by its absolute path, so that the commands it
    // echoes run from any folder.
    let folder = tempfile::tempdir().unwrap();
    let corpus = repository().join("corpus/ballet/bvh");
    let mut child = Command::new(env!("CARGO_BIN_EXE_choreo"))
        .arg("studio")
        .arg("--corpus")
        .arg(&corpus)
        .args(["--port", "0"])
        .current_dir(folder.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("choreo studio starts");
    let mut stdout = BufReader::new(child.stdout.take().unwrap());
    let mut line = String::new();
    stdout.read_line(&mut line).unwrap();
    let url = line
        .split_whitespace()
        .find(|w| w.starts_with("http://"))
        .unwrap()
        .to_string();
    use serde_json::json;
    let piece = http_post_json(
        &url,
        "/api/piece",
        &json!({"root": 0, "path": "41_enchainement_croise.bvh"}),
    );
    let varied = http_post_json(
        &url,
        "/api/vary",
        &json!({"piece": piece["id"], "ic": [9.0, 10.0, 10.0], "unit": "move"}),
    );
    // A hand-shuffled sequence keeping the recorded stage positions, smoothed by the
    // default method.
    let cards: Vec<serde_json::Value> = [3, 0, 7, 1]
        .iter()
        .map(|&k| json!({"piece": piece["id"], "move": k}))
        .collect();
    let shuffled = http_post_json(
        &url,
        "/api/shuffle",
        &json!({"cards": cards, "root": "recorded"}),
    );
    let mut made = Vec::new();
    for (result, method) in [(&varied, "hermite"), (&shuffled, "motion-graph")] {
        let result = result["result"].as_str().unwrap().to_string();
        let smoothed = http_post_json(
            &url,
            "/api/smooth",
            &json!({"result": result, "method": method}),
        );
        let commands = smoothed["command"].as_str().unwrap().to_string();
        let (status, exported) = http_get(&format!("{url}api/export/{result}/smoothed.bvh"));
        assert_eq!(status, 200);
        made.push((commands, exported));
    }
    interrupt(&child);
    wait_for_exit(&mut child, Duration::from_secs(10));

    let binary = env!("CARGO_BIN_EXE_choreo");
    for (commands, exported) in made {
        let run = tempfile::tempdir().unwrap();
        for command in commands.lines() {
            let shell = command.replacen("choreo ", &format!("'{binary}' "), 1);
            let output = Command::new("sh")
                .args(["-c", &shell])
                .current_dir(run.path())
                .output()
                .unwrap();
            assert!(
                output.status.success(),
                "{command}: {}",
                String::from_utf8_lossy(&output.stderr)
            );
        }
        let written = commands
            .rsplit(" -o ")
            .next()
            .unwrap()
            .trim()
            .trim_matches('\'');
        let from_commands = std::fs::read(run.path().join(written)).unwrap();
        assert!(
            from_commands == exported,
            "the smoothed BVH the studio exports differs from what `{commands}` writes"
        );
    }
}

#[test]
fn the_studio_warns_when_it_listens_beyond_loopback() {
    let (mut server, stderr) = start_studio(["--addr", "0.0.0.0:0"]);
    assert!(stderr.contains("is not a loopback address"), "{stderr}");
    interrupt(&server.child);
    assert!(wait_for_exit(&mut server.child, Duration::from_secs(10)).success());
}

#[test]
fn a_bad_corpus_is_one_line_and_exit_2() {
    let output = Command::new(env!("CARGO_BIN_EXE_choreo"))
        .args([
            "studio",
            "--corpus",
            "no/such/folder",
            "--addr",
            "127.0.0.1:0",
        ])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains("no/such/folder"), "{stderr}");
}

#[test]
fn outside_the_repository_the_studio_serves_the_built_in_corpus_from_a_cache() {
    let elsewhere = tempfile::tempdir().unwrap();
    let cache = tempfile::tempdir().unwrap();
    let start = || {
        let mut child = Command::new(env!("CARGO_BIN_EXE_choreo"))
            .args(["studio", "--port", "0"])
            .current_dir(elsewhere.path())
            .env("XDG_CACHE_HOME", cache.path())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("choreo studio starts");
        let mut stdout = BufReader::new(child.stdout.take().unwrap());
        let (mut notice, mut line) = (String::new(), String::new());
        stdout.read_line(&mut notice).unwrap();
        stdout.read_line(&mut line).unwrap();
        let url = line
            .split_whitespace()
            .find(|w| w.starts_with("http://"))
            .unwrap_or_else(|| panic!("expected the URL after the notice, got {line:?}"))
            .to_string();
        (Server { child, url, stdout }, notice)
    };
    let folder = cache
        .path()
        .join(format!("choreo/{}/ballet/bvh", env!("CARGO_PKG_VERSION")));
    let (mut server, notice) = start();
    assert!(
        notice.contains("no corpus/ballet/bvh in the current folder")
            && notice.contains(&folder.display().to_string()),
        "{notice}"
    );
    let (status, body) = http_get(&format!("{}api/overview", server.url));
    assert_eq!(status, 200);
    assert!(String::from_utf8_lossy(&body).contains("01_plies_first.bvh"));
    interrupt(&server.child);
    assert!(wait_for_exit(&mut server.child, Duration::from_secs(10)).success());
    // The cache holds the committed corpus, byte for byte, and a second start reuses it.
    let committed = repository().join("corpus/ballet/bvh");
    let mut names: Vec<_> = std::fs::read_dir(&committed)
        .unwrap()
        .map(|entry| entry.unwrap().file_name())
        .collect();
    names.sort();
    let mut cached: Vec<_> = std::fs::read_dir(&folder)
        .unwrap()
        .map(|entry| entry.unwrap().file_name())
        .collect();
    cached.sort();
    assert_eq!(cached, names);
    for name in &names {
        assert_eq!(
            std::fs::read(folder.join(name)).unwrap(),
            std::fs::read(committed.join(name)).unwrap(),
            "{name:?}"
        );
    }
    let written = std::fs::metadata(folder.join(&names[0]))
        .unwrap()
        .modified()
        .unwrap();
    let (mut again, _) = start();
    interrupt(&again.child);
    assert!(wait_for_exit(&mut again.child, Duration::from_secs(10)).success());
    let after = std::fs::metadata(folder.join(&names[0]))
        .unwrap()
        .modified()
        .unwrap();
    assert_eq!(written, after, "an unchanged cached file is not rewritten");
}

// ---- the browser ----

/// Chromium and its driver, or None (the test then says it skipped; CI must have them).
fn browser() -> Option<(PathBuf, PathBuf)> {
    let find = |names: &[&str]| {
        names.iter().find_map(|name| {
            std::env::var_os("PATH").and_then(|paths| {
                std::env::split_paths(&paths)
                    .map(|dir| dir.join(name))
                    .find(|path| path.is_file())
            })
        })
    };
    let chromium = find(&["chromium", "chromium-browser"]);
    let driver = find(&["chromedriver"]);
    match (chromium, driver) {
        (Some(c), Some(d)) => Some((c, d)),
        _ => {
            if std::env::var("CI").is_ok_and(|v| v == "true") {
                panic!("CI needs chromium and chromedriver (.ci/run installs them)");
            }
            eprintln!(
                "SKIPPED studio browser test: chromium and chromedriver not found (apt-get install chromium chromium-driver)"
            );
            None
        }
    }
}

struct Driver(Child);

impl Drop for Driver {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

fn start_driver(driver: &Path) -> (Driver, u16) {
    let port = free_port();
    let child = Command::new(driver)
        .arg(format!("--port={port}"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("chromedriver starts");
    let start = Instant::now();
    while TcpStream::connect(("127.0.0.1", port)).is_err() {
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "chromedriver did not listen"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    (Driver(child), port)
}

/// POST JSON to the driver (for the browser log, which fantoccini does not wrap).
fn driver_post(port: u16, path: &str, body: &str) -> String {
    let mut stream = TcpStream::connect(("127.0.0.1", port)).unwrap();
    write!(
        stream,
        "POST {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
        body.len()
    )
    .unwrap();
    // Read the head, then exactly the announced body (the driver may keep the connection).
    let mut reader = BufReader::new(stream);
    let mut head = String::new();
    let mut length = 0;
    loop {
        let mut line = String::new();
        reader.read_line(&mut line).unwrap();
        if let Some(value) = line.to_ascii_lowercase().strip_prefix("content-length:") {
            length = value.trim().parse().unwrap();
        }
        head.push_str(&line);
        if line == "\r\n" || line.is_empty() {
            break;
        }
    }
    let mut body = vec![0u8; length];
    reader.read_exact(&mut body).unwrap();
    head + &String::from_utf8_lossy(&body)
}

#[test]
fn in_a_browser_a_choreographer_varies_shuffles_smooths_and_exports() {
    let Some((chromium, driver)) = browser() else {
        return;
    };
    let (server, _) = start_studio(["--addr", "127.0.0.1:0"]);
    let (_driver, port) = start_driver(&driver);
    let profile = tempfile::tempdir().unwrap();
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    runtime.block_on(drive(&server.url, port, &chromium, profile.path()));
}

async fn drive(url: &str, port: u16, chromium: &Path, profile: &Path) {
    use fantoccini::actions::{InputSource, MouseActions, PointerAction, MOUSE_BUTTON_LEFT};
    use fantoccini::{ClientBuilder, Locator};
    use serde_json::json;

    let mut capabilities = serde_json::Map::new();
    capabilities.insert(
        "goog:chromeOptions".into(),
        json!({
            "binary": chromium,
            "args": ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                     "--disable-background-networking", "--disable-component-update", "--disable-sync",
                     "--disable-dev-shm-usage", "--window-size=1500,1200",
                     format!("--user-data-dir={}", profile.display())],
        }),
    );
    capabilities.insert("goog:loggingPrefs".into(), json!({"browser": "ALL"}));
    let client = ClientBuilder::new(hyper_util::client::legacy::connect::HttpConnector::new())
        .capabilities(capabilities)
        .connect(&format!("http://127.0.0.1:{port}"))
        .await
        .expect("a WebDriver session");

    let eval = |script: &'static str| {
        let client = client.clone();
        async move { client.execute(script, vec![]).await.unwrap() }
    };
    // Clicks the element `locator` finds, as a person would.
    let click = |locator: Locator<'static>| {
        let client = client.clone();
        async move { client.find(locator).await.unwrap().click().await.unwrap() }
    };
    // Chooses the option `value` of the menu `id`, as a person would.
    let choose = |id: &'static str, value: String| {
        let client = client.clone();
        async move {
            client
                .find(Locator::Id(id))
                .await
                .unwrap()
                .select_by_value(&value)
                .await
                .unwrap()
        }
    };
    // Chooses `file` in the page's upload picker.
    let upload = |file: PathBuf| {
        let client = client.clone();
        async move {
            client
                .find(Locator::Id("upload"))
                .await
                .unwrap()
                .send_keys(file.to_str().unwrap())
                .await
                .unwrap()
        }
    };
    // Drags the first move card with the pointer and drops it `x` pixels right of the
    // middle of `target`.
    let drag_first_card_onto = |target: fantoccini::elements::Element, x: f64| {
        let client = client.clone();
        async move {
            let cards = client.find_all(Locator::Css("#cards .card")).await.unwrap();
            let drag = MouseActions::new("mouse".into())
                .then(PointerAction::MoveToElement {
                    element: cards[0].clone(),
                    duration: None,
                    x: 0.0,
                    y: 0.0,
                })
                .then(PointerAction::Down {
                    button: MOUSE_BUTTON_LEFT,
                })
                .then(PointerAction::MoveToElement {
                    element: target,
                    duration: Some(Duration::from_millis(200)),
                    x,
                    y: 0.0,
                })
                .then(PointerAction::Up {
                    button: MOUSE_BUTTON_LEFT,
                });
            client.perform_actions(drag).await.unwrap();
        }
    };
    // Waits until no call is in flight and `condition` (a JS expression) holds.
    let wait_until = |condition: &str, what: &'static str| {
        let client = client.clone();
        let script = format!("return document.body.dataset.busy === '0' && !!({condition});");
        async move {
            let start = Instant::now();
            loop {
                if client.execute(&script, vec![]).await.unwrap() == json!(true) {
                    return;
                }
                let error = client
                    .execute(
                        "return document.getElementById('error').textContent;",
                        vec![],
                    )
                    .await
                    .unwrap();
                assert!(
                    start.elapsed() < Duration::from_secs(60),
                    "waited for {what}; page error: {error}"
                );
                tokio::time::sleep(Duration::from_millis(100)).await;
            }
        }
    };

    client.goto(url).await.unwrap();
    wait_until(
        "document.querySelectorAll('#piece-select option').length > 0",
        "the piece list",
    )
    .await;

    // Load a corpus piece: its moves become cards and its variation is drawn.
    choose("piece-select", "0/41_enchainement_croise.bvh".into()).await;
    click(Locator::Id("load-piece")).await;
    wait_until(
        "document.getElementById('map').dataset.signature",
        "the variation map",
    )
    .await;
    let first_map = eval("return document.getElementById('map').dataset.signature;").await;
    let cards = eval("return document.querySelectorAll('#cards .card').length;").await;
    assert!(cards.as_u64().unwrap() >= 3, "cards: {cards}");

    // The offset is shown signed, as `choreo vary --offsets` takes it: the default
    // -1e-3 puts the varied x 0.001 below the reference's.
    let offset = eval(
        "return [document.getElementById('offset-value').textContent, Number(document.getElementById('i0').value) - Number(document.getElementById('r0').value)];",
    )
    .await;
    assert_eq!(offset[0], "-1.00e-3", "{offset}");
    assert!(
        (offset[1].as_f64().unwrap() + 1e-3).abs() < 1e-9,
        "{offset}"
    );
    // An emptied initial-condition field is an error, not a silent 0.
    client
        .find(Locator::Id("i0"))
        .await
        .unwrap()
        .clear()
        .await
        .unwrap();
    eval("document.getElementById('i0').dispatchEvent(new Event('change')); return true;").await;
    let error =
        eval("const e = document.getElementById('error'); return e.hidden ? '' : e.textContent;")
            .await;
    assert!(
        error
            .as_str()
            .unwrap()
            .contains("varied IC: expected three numbers, found an empty field"),
        "{error}"
    );

    // Move the offset slider up a decade: a new map.
    let slider = client.find(Locator::Id("offset")).await.unwrap();
    slider.send_keys(&"\u{e014}".repeat(20)).await.unwrap();
    wait_until("document.getElementById('offset').value > -3", "the slider").await;
    wait_until(
        "document.getElementById('map').dataset.signature",
        "the new map",
    )
    .await;
    tokio::time::sleep(Duration::from_millis(300)).await;
    wait_until("true", "the last regeneration").await;
    let second_map = eval("return document.getElementById('map').dataset.signature;").await;
    assert_ne!(
        first_map, second_map,
        "moving the offset slider changes the map"
    );

    // Drag the first move card after the third: the sequence plays in the new order.
    let before =
        eval("return [...document.querySelectorAll('#cards .card')].map(c => c.dataset.label);")
            .await;
    let card_elements = client.find_all(Locator::Css("#cards .card")).await.unwrap();
    drag_first_card_onto(card_elements[2].clone(), 20.0).await;
    wait_until("document.body.dataset.result === 'shuffle'", "the sequence").await;
    let after =
        eval("return [...document.querySelectorAll('#cards .card')].map(c => c.dataset.label);")
            .await;
    let (before, after) = (before.as_array().unwrap(), after.as_array().unwrap());
    assert_eq!(before.len(), after.len());
    assert_ne!(before, after, "the drag reorders the cards");
    assert_eq!(after[0], before[1], "the second card now leads: {after:?}");
    assert!(
        after[1..=2].contains(&before[0]),
        "the dragged card sits after the third: {after:?}"
    );
    let boundaries =
        eval("return document.querySelectorAll('#cards .card.boundary').length;").await;
    assert!(
        boundaries.as_u64().unwrap() >= 1,
        "the reordered cards show boundaries"
    );

    // Add a move from another piece of the corpus from the palette: a new card at the end.
    let cards_before = eval("return document.querySelectorAll('#cards .card').length;").await;
    choose("palette-piece", "0/10_degages.bvh".into()).await;
    wait_until(
        "document.querySelector('#palette button')",
        "the palette's moves",
    )
    .await;
    click(Locator::Css("#palette button[data-move='1']")).await;
    wait_until(
        &format!("document.querySelectorAll('#cards .card').length === {cards_before} + 1"),
        "the added card",
    )
    .await;

    // Upload a piece on another skeleton: the timeline keeps its cards and the palette
    // offers the upload's moves; one added plays on the main joints, as splice does it.
    let folder = tempfile::tempdir().unwrap();
    let other = on_another_skeleton("05_tendus_seconde.bvh", folder.path());
    upload(other).await;
    wait_until(
        "document.getElementById('palette-piece').value.startsWith('upload:')",
        "the upload in the palette",
    )
    .await;
    wait_until(
        "document.querySelector('#palette button')",
        "the upload's moves",
    )
    .await;
    let cards_now = eval("return document.querySelectorAll('#cards .card').length;").await;
    assert_eq!(
        cards_now.as_u64().unwrap(),
        cards_before.as_u64().unwrap() + 1,
        "the upload keeps the timeline"
    );
    click(Locator::Css("#palette button[data-move='0']")).await;
    wait_until(
        &format!("document.querySelectorAll('#cards .card').length === {cards_before} + 2"),
        "the card from the other skeleton",
    )
    .await;
    tokio::time::sleep(Duration::from_millis(300)).await;
    wait_until("true", "the sequence with the other skeleton's move").await;
    let sequence = eval(
        "const r = window.choreoStudio.result; return [r.clip.parents.length, r.card_start_frames.length, r.boundaries.includes(r.card_start_frames[r.card_start_frames.length - 1])];",
    )
    .await;
    assert_eq!(
        sequence,
        json!([22, cards_before.as_u64().unwrap() + 2, true]),
        "the sequence plays every card on the 22 main joints, a boundary before the other rig's move"
    );

    // Smooth: the measures show before and after.
    click(Locator::Id("smooth")).await;
    wait_until("document.getElementById('export-smoothed')", "smoothing").await;
    let after_text = client
        .find(Locator::Id("measure-after"))
        .await
        .unwrap()
        .text()
        .await
        .unwrap();
    assert!(after_text.ends_with('°'), "after: {after_text}");

    // More of the corpus's path: typed beside the method, the smoothing changes and the
    // command it echoes says so.
    let default_smoothing = eval("return window.choreoStudio.smoothed.clip;").await;
    client
        .find(Locator::Id("path-weight"))
        .await
        .unwrap()
        .send_keys("1")
        .await
        .unwrap();
    click(Locator::Id("smooth")).await;
    wait_until(
        "window.choreoStudio.smoothed.command.includes('--path-weight 1 ')",
        "smoothing with the path weighted 1",
    )
    .await;
    let weighted_smoothing = eval("return window.choreoStudio.smoothed.clip;").await;
    assert_ne!(
        default_smoothing, weighted_smoothing,
        "the path weight changes the smoothing"
    );

    // Export the smoothed BVH; `choreo info` reads it.
    let href = client
        .find(Locator::Id("export-smoothed"))
        .await
        .unwrap()
        .prop("href")
        .await
        .unwrap()
        .unwrap();
    let (status, bvh) = http_get(&href);
    assert_eq!(status, 200);
    let file = folder.path().join("smoothed.bvh");
    std::fs::write(&file, bvh).unwrap();
    let info = Command::new(env!("CARGO_BIN_EXE_choreo"))
        .arg("info")
        .arg(&file)
        .output()
        .unwrap();
    assert!(
        info.status.success(),
        "{}",
        String::from_utf8_lossy(&info.stderr)
    );
    assert!(String::from_utf8_lossy(&info.stdout).contains("22 joints"));

    if let Ok(path) = std::env::var("CHOREO_STUDIO_SCREENSHOT") {
        eval("window.scrollTo(0, 0); return true;").await;
        std::fs::write(path, client.screenshot().await.unwrap()).unwrap();
    }

    // Play for a while: the page counts the animation frames it draws and the clip frames
    // they show (docs/benchmarks.md records a run; here only that playing advances).
    click(Locator::Id("play")).await;
    let seconds: f64 = std::env::var("CHOREO_STUDIO_PLAY_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1.0);
    tokio::time::sleep(Duration::from_secs_f64(seconds)).await;
    let playback = eval("return window.choreoPlayback;").await;
    eprintln!("studio playback over {seconds} s: {playback}");
    assert!(
        playback["ticks"].as_u64().unwrap() > 1 && playback["shown"].as_u64().unwrap() > 1,
        "playing draws frames: {playback}"
    );
    assert_eq!(playback["joints"], 22);

    // A piece that travels four body heights across the floor: at every moment every
    // figure (the source, the raw variation) is drawn inside its pane, with the camera
    // following the dancer and with the whole floor in view.
    click(Locator::Id("play")).await;
    let uploaded_before = eval("return document.getElementById('palette-piece').value;").await;
    let crossing = travelling("41_enchainement_croise.bvh", folder.path());
    upload(crossing).await;
    wait_until(
        &format!(
            "document.getElementById('palette-piece').value.startsWith('upload:') && document.getElementById('palette-piece').value !== {uploaded_before}"
        ),
        "the travelling piece's upload",
    )
    .await;
    let crossing_id = eval("return document.getElementById('palette-piece').value;").await;
    choose("piece-select", crossing_id.as_str().unwrap().into()).await;
    click(Locator::Id("load-piece")).await;
    wait_until(
        &format!(
            "window.choreoStudio.piece && window.choreoStudio.piece.id === {crossing_id} && window.choreoStudio.result"
        ),
        "the travelling piece's variation",
    )
    .await;
    for camera in ["follow", "stage"] {
        choose("camera", camera.into()).await;
        for position in [0, 250, 500, 750, 999] {
            let drawn = client
                .execute(
                    "const scrub = document.getElementById('scrub'); scrub.value = arguments[0]; \
                     scrub.dispatchEvent(new Event('input')); return window.choreoStudio.drawn;",
                    vec![json!(position)],
                )
                .await
                .unwrap();
            let figures = drawn.as_array().expect("the figures drawn");
            assert!(figures.len() >= 2, "source and variation drawn: {drawn}");
            assert!(
                figures.iter().all(|f| f["inside"] == json!(true)),
                "camera {camera}, scrub {position}/1000: every figure inside its pane: {drawn}"
            );
        }
    }

    // A card dropped on the left half of the last card lands just before it.
    let before =
        eval("return [...document.querySelectorAll('#cards .card')].map(c => c.dataset.label);")
            .await;
    let card_elements = client.find_all(Locator::Css("#cards .card")).await.unwrap();
    let last = card_elements.last().unwrap().clone();
    drag_first_card_onto(last, -10.0).await;
    wait_until("document.body.dataset.result === 'shuffle'", "the sequence").await;
    let after =
        eval("return [...document.querySelectorAll('#cards .card')].map(c => c.dataset.label);")
            .await;
    let (before, after) = (before.as_array().unwrap(), after.as_array().unwrap());
    let n = after.len();
    assert_eq!(
        (&after[n - 2], &after[n - 1]),
        (&before[0], &before[n - 1]),
        "the first card sits just before the last: {after:?}"
    );

    // A refused length says which field and what it takes; a piece loaded then shows no
    // panel of the previous result, and a valid length brings its variation.
    eval("const l = document.getElementById('length'); l.value = '2.5'; l.dispatchEvent(new Event('change')); return 0;").await;
    wait_until("!document.getElementById('error').hidden", "the refusal").await;
    let refusal = eval("return document.getElementById('error').textContent;").await;
    assert!(
        refusal
            .as_str()
            .unwrap()
            .contains("length \"2.5\": expected a whole number, 1 to 200000"),
        "{refusal}"
    );
    // A click on the error bar dismisses it.
    click(Locator::Id("error")).await;
    assert_eq!(
        eval("return document.getElementById('error').hidden;").await,
        json!(true)
    );
    choose("piece-select", "0/10_degages.bvh".into()).await;
    click(Locator::Id("load-piece")).await;
    wait_until(
        "document.body.dataset.result === ''",
        "the piece without a result",
    )
    .await;
    let panels = eval(
        "return [document.getElementById('measures').textContent, document.getElementById('analysis').textContent, document.querySelectorAll('#export-links a').length, document.getElementById('map').dataset.signature];",
    )
    .await;
    assert_eq!(
        panels,
        json!(["", "", 0, ""]),
        "stale panels after a refusal"
    );
    eval("const l = document.getElementById('length'); l.value = ''; l.dispatchEvent(new Event('change')); return 0;").await;
    wait_until(
        "document.body.dataset.result === 'variation'",
        "the new piece's variation",
    )
    .await;
    let analysis = eval("return document.getElementById('analysis').textContent;").await;
    assert!(analysis.as_str().unwrap().contains("units"), "{analysis}");

    // A varied x typed by hand moves the offset's label to the offset it makes, and the
    // slider then keeps a typed y.
    eval(
        "const i = document.getElementById('i0'); i.value = String(Number(document.getElementById('r0').value) - 0.5); i.dispatchEvent(new Event('input')); document.getElementById('i1').value = '12'; const s = document.getElementById('offset'); s.value = '-2'; s.dispatchEvent(new Event('input')); return 0;",
    )
    .await;
    // The slider's handler runs after the event's turn.
    tokio::time::sleep(Duration::from_millis(100)).await;
    let offset = eval(
        "return [document.getElementById('offset-value').textContent, document.getElementById('i1').value];",
    )
    .await;
    assert_eq!(offset, json!(["-1.00e-2", "12"]), "{offset}");
    let typed = eval("const i = document.getElementById('i0'); i.value = String(Number(document.getElementById('r0').value) - 0.5); i.dispatchEvent(new Event('input')); return document.getElementById('offset-value').textContent;").await;
    assert_eq!(typed, json!("-5.00e-1"));
    wait_until(
        "document.body.dataset.result === 'variation'",
        "the variation",
    )
    .await;

    // "reset view" puts an orbited camera back where it started.
    eval("window.choreoStudio.yaw = 1.2; window.choreoStudio.zoom = 3; return 0;").await;
    click(Locator::Id("reset-view")).await;
    let view = eval(
        "return [window.choreoStudio.yaw, window.choreoStudio.pitch, window.choreoStudio.zoom];",
    )
    .await;
    assert_eq!(view, json!([-0.6, 0.3, 1]));

    // In a narrower window the right column goes below the player, still usable.
    client.set_window_size(1024, 1200).await.unwrap();
    let right =
        eval("return document.getElementById('right').getBoundingClientRect().width;").await;
    assert!(
        right.as_f64().unwrap() >= 360.0,
        "the right column: {right} px wide"
    );
    client.set_window_size(1500, 1200).await.unwrap();

    // No error in the browser's console, and none shown in the page.
    let page_error = eval("return document.getElementById('error').textContent;").await;
    assert_eq!(page_error, json!(""));
    let session = client.session_id().await.unwrap().unwrap();
    let log = driver_post(
        port,
        &format!("/session/{session}/se/log"),
        r#"{"type":"browser"}"#,
    );
    assert!(log.starts_with("HTTP/1.1 200"), "the browser log: {log}");
    let body = &log[log.find("\r\n\r\n").unwrap() + 4..];
    let entries: serde_json::Value = serde_json::from_str(body.trim()).expect("the log as JSON");
    let severe: Vec<&serde_json::Value> = entries["value"]
        .as_array()
        .expect("a list of log entries")
        .iter()
        .filter(|e| e["level"] == "SEVERE")
        .collect();
    assert!(severe.is_empty(), "browser console errors: {severe:?}");
    client.close().await.unwrap();
}

//! The studio's JSON API against a real server on an ephemeral loopback port, over
//! plain HTTP/1.1, as the page (or any client) talks to it. The corpus is the repository's
//! authored ballet corpus.

use choreo_studio::http::serve;
use choreo_studio::{Studio, StudioConfig};
use choreo_tween::graph::{GraphOptions, MotionGraph};
use serde_json::{json, Value};
use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

fn corpus_folder() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../corpus/ballet/bvh")
}

/// Starts a server over `corpus` on its own runtime thread; returns its address.
fn start(corpus: Vec<PathBuf>) -> SocketAddr {
    let studio = Studio::open(StudioConfig {
        corpus,
        load: Default::default(),
    })
    .expect("the studio opens its corpus");
    let (sender, receiver) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let runtime = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(2)
            .enable_all()
            .build()
            .unwrap();
        runtime.block_on(async move {
            let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
            sender.send(listener.local_addr().unwrap()).unwrap();
            serve(Arc::new(studio), listener, std::future::pending())
                .await
                .unwrap();
        });
    });
    receiver.recv().unwrap()
}

/// One server over the ballet corpus for every test of this file.
fn server() -> SocketAddr {
    static SERVER: OnceLock<SocketAddr> = OnceLock::new();
    *SERVER.get_or_init(|| start(vec![corpus_folder()]))
}

struct Reply {
    status: u16,
    headers: String,
    body: Vec<u8>,
}

impl Reply {
    fn json(&self) -> Value {
        serde_json::from_slice(&self.body).unwrap_or_else(|e| {
            panic!(
                "expected JSON ({e}), got {:?}",
                String::from_utf8_lossy(&self.body)
            )
        })
    }
    fn text(&self) -> String {
        String::from_utf8_lossy(&self.body).into_owned()
    }
}

/// A request with `Connection: close`; the reply read to its end.
fn request(addr: SocketAddr, method: &str, path: &str, host: &str, body: &[u8]) -> Reply {
    let mut stream = TcpStream::connect(addr).unwrap();
    let head = format!(
        "{method} {path} HTTP/1.1\r\nHost: {host}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
        body.len()
    );
    stream.write_all(head.as_bytes()).unwrap();
    stream.write_all(body).unwrap();
    let mut raw = Vec::new();
    stream.read_to_end(&mut raw).unwrap();
    let split = raw
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .expect("a complete HTTP head");
    let headers = String::from_utf8_lossy(&raw[..split]).into_owned();
    let status = headers.split(' ').nth(1).unwrap().parse().unwrap();
    let mut body = raw[split + 4..].to_vec();
    if headers
        .to_ascii_lowercase()
        .contains("transfer-encoding: chunked")
    {
        body = dechunk(&body);
    }
    Reply {
        status,
        headers,
        body,
    }
}

fn dechunk(mut data: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    loop {
        let line_end = data.windows(2).position(|w| w == b"\r\n").unwrap();
        let size =
            usize::from_str_radix(std::str::from_utf8(&data[..line_end]).unwrap().trim(), 16)
                .unwrap();
        if size == 0 {
            return out;
        }
        out.extend_from_slice(&data[line_end + 2..line_end + 2 + size]);
        data = &data[line_end + 4 + size..];
    }
}

fn get(path: &str) -> Reply {
    let addr = server();
    request(addr, "GET", path, &addr.to_string(), b"")
}

fn post(path: &str, body: Value) -> Reply {
    let addr = server();
    request(
        addr,
        "POST",
        path,
        &addr.to_string(),
        body.to_string().as_bytes(),
    )
}

fn ok(reply: Reply) -> Value {
    assert_eq!(reply.status, 200, "{}", reply.text());
    reply.json()
}

/// The one-line error of a refused call.
fn error_of(reply: &Reply) -> String {
    assert!(
        reply.status >= 400,
        "expected an error, got {}",
        reply.status
    );
    let message = reply.json()["error"]
        .as_str()
        .expect("an error message")
        .to_string();
    assert!(!message.contains('\n'), "one line: {message}");
    message
}

fn load(path: &str) -> Value {
    ok(post("/api/piece", json!({"root": 0, "path": path})))
}

fn vary(piece: &str, ic: [f64; 3], unit: &str) -> Value {
    ok(post(
        "/api/vary",
        json!({"piece": piece, "system": "lorenz", "ic": ic, "mapping": "nearest", "unit": unit}),
    ))
}

#[test]
fn the_page_and_its_assets_come_from_the_binary_and_load_nothing_from_elsewhere() {
    let page = get("/");
    assert_eq!(page.status, 200);
    assert!(page.headers.contains("text/html"));
    let html = page.text();
    for id in [
        "stage",
        "offset",
        "cards",
        "smooth",
        "tween",
        "map",
        "attractor",
        "export-links",
    ] {
        assert!(html.contains(&format!("id=\"{id}\"")), "the page has #{id}");
    }
    for asset in ["/studio.js", "/studio.css"] {
        let reply = get(asset);
        assert_eq!(reply.status, 200, "{asset}");
        let text = reply.text();
        assert!(
            !text.contains("http://") && !text.contains("https://"),
            "{asset} names no other host"
        );
    }
    assert!(!html.contains("http://") && !html.contains("https://"));
    let missing = get("/nothing-here");
    assert_eq!(missing.status, 404);
    error_of(&missing);
    // A call made with the wrong method: 405, the one-line error, and the Allow header.
    let addr = server();
    for (method, path, allowed) in [
        ("GET", "/api/vary", "POST"),
        ("DELETE", "/api/overview", "GET"),
        ("PUT", "/", "GET"),
    ] {
        let reply = request(addr, method, path, &addr.to_string(), b"");
        assert_eq!(reply.status, 405, "{method} {path}");
        assert!(error_of(&reply).starts_with(&format!("{method} {path}:")));
        assert!(
            reply
                .headers
                .to_ascii_lowercase()
                .contains(&format!("allow: {}", allowed.to_ascii_lowercase())),
            "{method} {path}: {}",
            reply.headers
        );
    }
}

#[test]
fn the_overview_lists_the_corpus_pieces_and_the_choices() {
    let overview = ok(get("/api/overview"));
    let pieces = overview["pieces"].as_array().unwrap();
    let on_disk = std::fs::read_dir(corpus_folder()).unwrap().count();
    assert_eq!(pieces.len(), on_disk);
    assert!(pieces.iter().any(|p| p["path"] == "01_plies_first.bvh"));
    assert_eq!(overview["model"]["clips"], on_disk);
    assert!(
        overview["model"]["frame_change_p99_deg_per_s"]
            .as_f64()
            .unwrap()
            > 0.0
    );
    let systems: Vec<&str> = overview["systems"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    assert_eq!(systems, ["lorenz", "rossler"]);
    // The tween crate's methods, its default first; the root choices of `--root`.
    let methods: Vec<&str> = overview["tween_methods"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m.as_str().unwrap())
        .collect();
    assert_eq!(methods[0], choreo_tween::method::DEFAULT_METHOD);
    let mut sorted = methods.clone();
    sorted.sort_unstable();
    let mut known = choreo_tween::method::USER_METHODS.to_vec();
    known.sort_unstable();
    assert_eq!(sorted, known);
    assert_eq!(overview["root_paths"], json!(["continue", "recorded"]));
}

/// The root joint's translation at every frame of a BVH export.
fn root_track(result: &str) -> Vec<[f64; 3]> {
    let text = get(&format!("/api/export/{result}/raw.bvh")).text();
    let clip = choreo_motion::bvh::parse_bvh(&text, Path::new("raw.bvh")).unwrap();
    clip.poses
        .iter()
        .map(|p| p.root_position.to_array())
        .collect()
}

#[test]
fn the_root_follows_the_commands_floor_rule_and_recorded_keeps_the_stage_positions() {
    let piece = load("41_enchainement_croise.bvh");
    let id = piece["id"].as_str().unwrap();
    let source = {
        let path = corpus_folder().join("41_enchainement_croise.bvh");
        choreo_motion::bvh::read_bvh(&path).unwrap()
    };
    let with_root = |root: &str| {
        ok(post(
            "/api/vary",
            json!({"piece": id, "ic": [9.0, 10.0, 10.0], "unit": "move", "root": root}),
        ))
    };
    let (continued, recorded) = (with_root("continue"), with_root("recorded"));
    assert_eq!(continued["map"]["chosen"], recorded["map"]["chosen"]);
    let units: Vec<[usize; 2]> = serde_json::from_value(recorded["map"]["units"].clone()).unwrap();
    let chosen: Vec<usize> = serde_json::from_value(recorded["map"]["chosen"].clone()).unwrap();
    let starts: Vec<usize> = serde_json::from_value(recorded["unit_start_frames"].clone()).unwrap();
    let (kept, moved) = (
        root_track(recorded["result"].as_str().unwrap()),
        root_track(continued["result"].as_str().unwrap()),
    );
    let mut differs = false;
    for (position, &unit) in chosen.iter().enumerate() {
        let recorded_at = kept[starts[position]];
        let source_at = source.poses[units[unit][0]].root_position.to_array();
        for axis in 0..3 {
            assert!(
                (recorded_at[axis] - source_at[axis]).abs() < 1e-3,
                "recorded keeps the stage position"
            );
        }
        differs |= (moved[starts[position]][0] - recorded_at[0]).abs() > 1e-3
            || (moved[starts[position]][2] - recorded_at[2]).abs() > 1e-3;
    }
    assert!(differs, "continue moves the runs on the floor");
    assert!(continued["command"]
        .as_str()
        .unwrap()
        .contains("--root continue"));
    assert!(recorded["command"]
        .as_str()
        .unwrap()
        .contains("--root recorded"));
    let bad = post("/api/vary", json!({"piece": id, "root": "floating"}));
    assert_eq!(bad.status, 422);
    assert!(error_of(&bad).contains("expected continue or recorded"));
}

#[test]
fn the_exported_maps_are_the_commands_map_files() {
    let piece = load("01_plies_first.bvh");
    let id = piece["id"].as_str().unwrap();
    let varied = vary(id, [9.5, 10.0, 10.0], "move");
    let result = varied["result"].as_str().unwrap();
    let text = get(&format!("/api/export/{result}/map.json")).text();
    let map = choreo_chaos::map::VariationMap::from_json(&text, Path::new("map.json")).unwrap();
    let frames = varied["clip"]["frames"].as_u64().unwrap() as usize;
    map.check_clip(
        Path::new("map.json"),
        Path::new("01_plies_first_variation.bvh"),
        frames,
    )
    .unwrap();
    assert!(!map.is_splice());
    // A hand-shuffled sequence has the map `choreo splice --map` writes.
    let cards = json!([{"piece": id, "move": 1}, {"piece": id, "move": 0}]);
    let sequence = ok(post("/api/shuffle", json!({"cards": cards})));
    let result = sequence["result"].as_str().unwrap();
    let text = get(&format!("/api/export/{result}/map.json")).text();
    let map = choreo_chaos::map::VariationMap::from_json(&text, Path::new("shuffle.json")).unwrap();
    assert!(map.is_splice());
    assert_eq!(map.chosen, [1, 0]);
    assert_eq!(json!(map.boundaries), sequence["boundaries"]);
    assert!(sequence["command"]
        .as_str()
        .unwrap()
        .contains("--map shuffle.json"));
    let smoothed = ok(post("/api/smooth", json!({"result": result})));
    // The smooth echoed applies the sequence's root rule, as the splice echoed did.
    assert!(smoothed["command"].as_str().unwrap().contains(&format!(
        "--map shuffle.json --root continue --method {}",
        choreo_tween::method::DEFAULT_METHOD
    )));
    // Another of the tween crate's methods, learned from the corpus on first use.
    let per_joint = ok(post(
        "/api/smooth",
        json!({"result": result, "method": "hermite"}),
    ));
    assert!(per_joint["command"]
        .as_str()
        .unwrap()
        .contains("--method hermite"));
    assert_eq!(
        per_joint["reports"].as_array().unwrap().len(),
        1,
        "{per_joint}"
    );
}

#[test]
fn a_variation_opens_like_the_source_then_departs_and_its_exports_are_readable() {
    let piece = load("41_enchainement_croise.bvh");
    let id = piece["id"].as_str().unwrap();
    let frames = piece["clip"]["frames"].as_u64().unwrap() as usize;
    let joints = piece["clip"]["parents"].as_array().unwrap().len();
    assert_eq!(
        piece["clip"]["positions"].as_array().unwrap().len(),
        frames * joints * 3
    );

    // The reference's own initial condition replays the source: no boundary.
    let same = vary(id, [10.0, 10.0, 10.0], "frame");
    let chosen: Vec<u64> = serde_json::from_value(same["map"]["chosen"].clone()).unwrap();
    assert_eq!(chosen, (0..frames as u64).collect::<Vec<_>>());
    assert_eq!(same["measures"]["boundaries"], 0);

    let varied = vary(id, [9.99, 10.0, 10.0], "frame");
    let boundaries = varied["map"]["boundaries"].as_array().unwrap();
    assert!(!boundaries.is_empty());
    assert_eq!(varied["clip"]["boundaries"], varied["map"]["boundaries"]);
    let opening = varied["analysis"]["opening"].as_u64().unwrap();
    assert!(opening > 0 && (opening as usize) < frames);
    assert!(
        varied["measures"]["largest_jump_before_deg"]
            .as_f64()
            .unwrap()
            > 0.0
    );
    assert_eq!(
        varied["attractor"]["samples"].as_array().unwrap().len(),
        frames
    );
    assert_eq!(varied["attractor"]["joined"], json!([true, true]));
    // A variation long enough that the drawn states lie far apart is drawn as dots.
    let long = ok(post(
        "/api/vary",
        json!({"piece": id, "ic": [9.99, 10.0, 10.0], "unit": "frame", "length": 20000}),
    ));
    assert_eq!(long["attractor"]["joined"], json!([true, false]));
    let command = varied["command"].as_str().unwrap();
    assert!(
        command.starts_with("choreo vary corpus/")
            || command.contains("corpus/ballet/bvh/41_enchainement_croise.bvh"),
        "{command}"
    );
    assert!(command.contains("--ic 9.99,10,10"), "{command}");

    // Exports: a BVH the motion crate reads back with the variation's frames, the map
    // JSON in `vary --map`'s form, and both figures in both formats.
    let result = varied["result"].as_str().unwrap();
    let bvh = get(&format!("/api/export/{result}/raw.bvh"));
    assert_eq!(bvh.status, 200);
    assert!(bvh
        .headers
        .contains("attachment; filename=\"41_enchainement_croise_variation.bvh\""));
    let clip = choreo_motion::bvh::parse_bvh(&bvh.text(), Path::new("export.bvh")).unwrap();
    assert_eq!(
        clip.frames(),
        varied["clip"]["frames"].as_u64().unwrap() as usize
    );
    let map = ok(get(&format!("/api/export/{result}/map.json")));
    assert_eq!(map["chosen"], varied["map"]["chosen"]);
    assert_eq!(map["boundaries"], varied["map"]["boundaries"]);
    for figure in ["map", "attractor"] {
        let png = get(&format!("/api/export/{result}/{figure}.png"));
        assert_eq!(png.status, 200);
        assert_eq!(&png.body[1..4], b"PNG", "{figure}.png");
        let svg = get(&format!("/api/export/{result}/{figure}.svg")).text();
        assert!(svg.contains("<svg"), "{figure}.svg");
    }
    assert!(get(&format!("/api/export/{result}/command.txt"))
        .text()
        .starts_with("choreo vary "));
    // An unknown export kind is not there (404), as is a figure in a format not made
    // (422 for a setting refused).
    for (kind, status, message) in [
        ("foo.bvh", 404, "unknown (expected raw.bvh"),
        ("map", 404, "unknown"),
        ("map.gif", 422, "expected .png or .svg"),
    ] {
        let reply = get(&format!("/api/export/{result}/{kind}"));
        assert_eq!(reply.status, status, "{kind}");
        assert!(error_of(&reply).contains(message), "{kind}");
    }
    // Not smoothed yet: the smoothed BVH is not there, said on one line.
    let missing = get(&format!("/api/export/{result}/smoothed.bvh"));
    assert_eq!(missing.status, 404);
    assert!(error_of(&missing).contains("not smoothed"));
}

#[test]
fn smoothing_brings_the_largest_jump_down_and_exports_the_smoothed_bvh() {
    let piece = load("41_enchainement_croise.bvh");
    let varied = vary(piece["id"].as_str().unwrap(), [9.0, 10.0, 10.0], "move");
    let result = varied["result"].as_str().unwrap();
    assert!(varied["measures"]["boundaries"].as_u64().unwrap() > 0);
    let smoothed = ok(post(
        "/api/smooth",
        json!({"result": result, "method": "hermite"}),
    ));
    let before = smoothed["measures"]["largest_jump_before_deg"]
        .as_f64()
        .unwrap();
    let after = smoothed["measures"]["largest_jump_after_deg"]
        .as_f64()
        .unwrap();
    assert!(after < before, "after {after} < before {before}");
    assert!(!smoothed["reports"].as_array().unwrap().is_empty());
    assert!(smoothed["command"]
        .as_str()
        .unwrap()
        .contains("\nchoreo smooth "));
    let bvh = get(&format!("/api/export/{result}/smoothed.bvh"));
    assert_eq!(bvh.status, 200);
    let clip = choreo_motion::bvh::parse_bvh(&bvh.text(), Path::new("smoothed.bvh")).unwrap();
    assert_eq!(
        clip.frames(),
        varied["clip"]["frames"].as_u64().unwrap() as usize
    );
    let unknown = post("/api/smooth", json!({"result": result, "method": "magic"}));
    assert_eq!(
        unknown.status, 422,
        "an unknown method is a setting the studio refuses"
    );
    assert!(error_of(&unknown).contains("tween method \"magic\""));
    let long = post(
        "/api/smooth",
        json!({"result": result, "method": "m".repeat(20_000)}),
    );
    assert_eq!(long.status, 422);
    assert!(error_of(&long).contains("... (20000 bytes): expected one of"));
}

/// A corpus piece's BVH text on a rig with one more joint than the main ones: a thumb
/// under the left wrist, bent a little differently on every frame.
fn with_a_thumb(piece: &str) -> String {
    let mut clip = choreo_motion::bvh::read_bvh(&corpus_folder().join(piece)).unwrap();
    let mut joints = clip.skeleton.joints().to_vec();
    let wrist = clip.skeleton.index_of("l_wrist").unwrap();
    let mut thumb = joints[wrist].clone();
    thumb.name = "l_thumb".into();
    thumb.parent = Some(wrist);
    thumb.offset = glam::DVec3::new(0.0, -0.04, 0.0);
    thumb.end_site = Some(thumb.offset);
    joints.push(thumb);
    clip.skeleton = choreo_motion::Skeleton::new(joints).unwrap();
    for (frame, pose) in clip.poses.iter_mut().enumerate() {
        pose.rotations
            .push(glam::DQuat::from_rotation_x(0.01 * (frame % 40) as f64));
        if !pose.translations.is_empty() {
            pose.translations.push(glam::DVec3::ZERO);
        }
    }
    choreo_motion::bvh::write_bvh(&clip)
}

#[test]
fn smoothing_keeps_the_result_on_its_own_skeleton_and_the_command_file_holds_both_commands() {
    let text = with_a_thumb("41_enchainement_croise.bvh");
    let upload = ok(post(
        "/api/upload",
        json!({"name": "thumb_rig.bvh", "text": text}),
    ));
    let varied = vary(upload["id"].as_str().unwrap(), [9.0, 10.0, 10.0], "move");
    let result = varied["result"].as_str().unwrap();
    let raw = get(&format!("/api/export/{result}/raw.bvh"));
    let raw = choreo_motion::bvh::parse_bvh(&raw.text(), Path::new("raw.bvh")).unwrap();
    assert_eq!(raw.skeleton.len(), 23);
    let smoothed = ok(post("/api/smooth", json!({"result": result})));
    let note = smoothed["skeleton_note"].as_str().unwrap();
    assert!(
        note.starts_with("kept the input's skeleton (23 joints)"),
        "{note}"
    );
    let bvh = get(&format!("/api/export/{result}/smoothed.bvh"));
    let clip = choreo_motion::bvh::parse_bvh(&bvh.text(), Path::new("smoothed.bvh")).unwrap();
    assert_eq!(
        clip.skeleton, raw.skeleton,
        "the smoothed BVH is on the raw one's skeleton, as `choreo smooth` writes it"
    );
    // Outside the replaced windows every joint, the thumb too, is the raw clip's.
    let replaced: Vec<(usize, usize)> = smoothed["reports"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            (
                r["first"].as_u64().unwrap() as usize,
                r["last"].as_u64().unwrap() as usize,
            )
        })
        .collect();
    assert!(!replaced.is_empty());
    let thumb = raw.skeleton.index_of("l_thumb").unwrap();
    for frame in 0..raw.frames() {
        if replaced
            .iter()
            .any(|&(first, last)| (first..=last).contains(&frame))
        {
            continue;
        }
        let angle =
            raw.poses[frame].rotations[thumb].angle_between(clip.poses[frame].rotations[thumb]);
        assert!(
            angle < 1e-6,
            "frame {frame}: the thumb moved by {angle} rad"
        );
    }
    // The command file makes the raw clip and then the smoothed one.
    let commands = get(&format!("/api/export/{result}/command.txt")).text();
    let lines: Vec<&str> = commands.lines().collect();
    assert_eq!(lines.len(), 2, "{commands}");
    assert!(lines[0].starts_with("choreo vary "), "{commands}");
    assert!(
        lines[1].starts_with("choreo smooth thumb_rig_variation.bvh "),
        "{commands}"
    );
    assert_eq!(commands.trim_end(), smoothed["command"].as_str().unwrap());
    // A window the command line refuses is refused here too, and smooths nothing.
    for window in [0, 501, 100_000] {
        let reply = post("/api/smooth", json!({"result": result, "window": window}));
        assert_eq!(reply.status, 422, "window {window}");
        assert!(
            error_of(&reply).contains("expected 1 to 500 frames on each side of a boundary"),
            "window {window}"
        );
    }
    let again = get(&format!("/api/export/{result}/smoothed.bvh"));
    assert_eq!(
        again.text(),
        bvh.text(),
        "the refused smoothings left the last one"
    );
}

#[test]
fn a_variations_moves_as_cards_replay_it_frame_for_frame() {
    // The page's "cards in the variation's order": each output position's move a card.
    let piece = load("41_enchainement_croise.bvh");
    let id = piece["id"].as_str().unwrap();
    let varied = vary(id, [9.0, 10.0, 10.0], "move");
    let chosen = varied["map"]["chosen"].as_array().unwrap();
    assert!(chosen.len() > 3);
    let cards: Vec<Value> = chosen
        .iter()
        .map(|k| json!({"piece": id, "move": k}))
        .collect();
    let sequence = ok(post("/api/shuffle", json!({"cards": cards})));
    assert_eq!(sequence["clip"]["frames"], varied["clip"]["frames"]);
    assert_eq!(
        sequence["boundaries"], varied["map"]["boundaries"],
        "a boundary where the variation jumps, none where it plays on"
    );
    let (a, b) = (
        varied["clip"]["positions"].as_array().unwrap(),
        sequence["clip"]["positions"].as_array().unwrap(),
    );
    let largest = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x.as_f64().unwrap() - y.as_f64().unwrap()).abs())
        .fold(0.0, f64::max);
    assert!(largest < 1e-4, "the same frames, up to {largest}");
}

#[test]
fn a_piece_of_a_rig_without_toes_smooths_and_tweens_with_the_corpus_learned_on_its_roles() {
    let piece = choreo_motion::bvh::read_bvh(&corpus_folder().join("10_degages.bvh")).unwrap();
    let names: Vec<&str> = piece
        .skeleton
        .joints()
        .iter()
        .map(|j| j.name.as_str())
        .filter(|name| !name.ends_with("_toe"))
        .collect();
    let no_toes = choreo_motion::reduce::reduce_to_joints(&piece, &names).unwrap();
    assert_eq!(no_toes.skeleton.len(), 20);
    let upload = ok(post(
        "/api/upload",
        json!({"name": "no_toes.bvh", "text": choreo_motion::bvh::write_bvh(&no_toes)}),
    ));
    let id = upload["id"].as_str().unwrap();
    let varied = vary(id, [9.0, 10.0, 10.0], "move");
    let result = varied["result"].as_str().unwrap();
    let smoothed = ok(post("/api/smooth", json!({"result": result})));
    let before = smoothed["measures"]["largest_jump_before_deg"]
        .as_f64()
        .unwrap();
    let after = smoothed["measures"]["largest_jump_after_deg"]
        .as_f64()
        .unwrap();
    assert!(after < before, "after {after} < before {before}");
    let bvh = get(&format!("/api/export/{result}/smoothed.bvh"));
    let clip = choreo_motion::bvh::parse_bvh(&bvh.text(), Path::new("smoothed.bvh")).unwrap();
    assert_eq!(clip.skeleton.len(), 20, "on the rig's own 20 joints");
    let tween = ok(post(
        "/api/tween",
        json!({"from": {"piece": id, "frame": 10}, "to": {"piece": id, "frame": 60}, "frames": 12}),
    ));
    assert_eq!(tween["clip"]["frames"], 14);
}

#[test]
fn a_hand_shuffled_sequence_marks_a_boundary_where_a_card_does_not_continue() {
    let first = load("01_plies_first.bvh");
    let other = load("10_degages.bvh");
    let (a, b) = (first["id"].as_str().unwrap(), other["id"].as_str().unwrap());
    let moves = first["moves"].as_array().unwrap();
    assert!(moves.len() >= 3, "the piece has moves to shuffle");
    let cards = json!([{"piece": a, "move": 0}, {"piece": a, "move": 1}, {"piece": a, "move": 0}, {"piece": b, "move": 0}]);
    let sequence = ok(post("/api/shuffle", json!({"cards": cards})));
    let starts: Vec<usize> = serde_json::from_value(sequence["card_start_frames"].clone()).unwrap();
    let boundaries: Vec<usize> = serde_json::from_value(sequence["boundaries"].clone()).unwrap();
    // Cards 0 and 1 continue each other; 2 and 3 jump.
    assert_eq!(boundaries, vec![starts[2], starts[3]]);
    let length = |m: &Value| (m[1].as_u64().unwrap() - m[0].as_u64().unwrap()) as usize;
    let expected = length(&moves[0]) * 2 + length(&moves[1]) + length(&other["moves"][0]);
    assert_eq!(
        sequence["clip"]["frames"].as_u64().unwrap() as usize,
        expected
    );
    assert!(sequence["command"]
        .as_str()
        .unwrap()
        .contains("01_plies_first.bvh@move:1"));

    let past = post(
        "/api/shuffle",
        json!({"cards": [{"piece": a, "move": 999}]}),
    );
    assert_eq!(past.status, 422);
    assert!(error_of(&past).contains("@move:999: the piece has"));
    let unknown = post(
        "/api/shuffle",
        json!({"cards": [{"piece": "corpus:0:nothing.bvh", "move": 0}]}),
    );
    assert_eq!(unknown.status, 404);
    error_of(&unknown);

    // A sequence beyond the result limit is refused before it is made: a still clip of
    // 2000 frames is one move, and 51 cards of it hold 102000 frames.
    let mut still = String::from("HIERARCHY\nROOT hip\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n  End Site\n  {\n    OFFSET 0 1 0\n  }\n}\nMOTION\nFrames: 2000\nFrame Time: 0.0333333\n");
    still.push_str(&"0 0 0 0 0 0\n".repeat(2000));
    let upload = ok(post(
        "/api/upload",
        json!({"name": "still.bvh", "text": still}),
    ));
    assert_eq!(upload["moves"], json!([[0, 2000]]));
    let card = json!({"piece": upload["id"], "move": 0});
    let too_long = post("/api/shuffle", json!({"cards": vec![card.clone(); 51]}));
    assert_eq!(too_long.status, 422);
    assert_eq!(
        error_of(&too_long),
        "51 cards: the sequence would hold 102000 frames, expected at most 100000 (ask for fewer)"
    );
    assert_eq!(choreo_studio::MAX_RESULT_FRAMES, 100_000);
    let at_limit = ok(post("/api/shuffle", json!({"cards": vec![card; 50]})));
    assert_eq!(at_limit["clip"]["frames"], 100_000);
}

#[test]
fn a_tween_has_the_asked_length_and_says_what_explain_says() {
    let piece = load("05_tendus_seconde.bvh");
    let id = piece["id"].as_str().unwrap();
    let tween = ok(post(
        "/api/tween",
        json!({"from": {"piece": id, "frame": 20}, "to": {"piece": id, "frame": 120}, "frames": 15}),
    ));
    assert_eq!(tween["clip"]["frames"], 17);
    let explain = tween["explain"].as_str().unwrap();
    // The default method's explanation: the corpus frames its path borrowed.
    assert!(
        explain.starts_with("15 frames between A and B"),
        "{explain}"
    );
    assert!(explain.contains(" borrow "), "{explain}");
    assert!(tween["command"].as_str().unwrap().contains("--frames 15"));
    assert!(!explain.contains("starts from rest"), "{explain}");
    // From the clip's first frame there is no velocity to carry: it says so, as the
    // command line does.
    let from_first = ok(post(
        "/api/tween",
        json!({"from": {"piece": id, "frame": 0}, "to": {"piece": id, "frame": 120}, "frames": 15}),
    ));
    let explain = from_first["explain"].as_str().unwrap();
    assert!(
        explain.ends_with("the tween starts from rest at A."),
        "{explain}"
    );
    let past = post(
        "/api/tween",
        json!({"from": {"piece": id, "frame": 20}, "to": {"piece": id, "frame": 100000}}),
    );
    assert_eq!(past.status, 422);
    assert!(error_of(&past).contains("past the clip's last frame"));
    // The lengths `choreo tween --frames` takes, so that the command shown runs.
    for frames in [0, 1001] {
        let refused = post(
            "/api/tween",
            json!({"from": {"piece": id, "frame": 20}, "to": {"piece": id, "frame": 120}, "frames": frames}),
        );
        assert_eq!(refused.status, 422);
        assert!(error_of(&refused).contains("frames: expected 1 to 1000 between A and B"));
    }
}

#[test]
fn a_path_weight_moves_the_motion_graph_tween_and_goes_into_the_command() {
    let piece = load("05_tendus_seconde.bvh");
    let id = piece["id"].as_str().unwrap();
    let tween = |extra: Value| -> Reply {
        let mut body = json!({"from": {"piece": id, "frame": 20}, "to": {"piece": id, "frame": 120}, "frames": 15});
        body.as_object_mut()
            .unwrap()
            .extend(extra.as_object().unwrap().clone());
        post("/api/tween", body)
    };
    let default = ok(tween(json!({})));
    let quarter = ok(tween(json!({"path_weight": 0.25})));
    let curve = ok(tween(json!({"path_weight": 0.0})));
    let path = ok(tween(json!({"path_weight": 1.0})));
    assert_eq!(
        default["clip"], quarter["clip"],
        "the default weight is 0.25"
    );
    assert_ne!(curve["clip"], path["clip"]);
    assert_ne!(default["clip"], path["clip"]);
    assert!(path["command"]
        .as_str()
        .unwrap()
        .contains(" --path-weight 1 "));
    assert!(!default["command"]
        .as_str()
        .unwrap()
        .contains("--path-weight"));
    let outside = tween(json!({"path_weight": 1.5}));
    assert!(error_of(&outside).contains("expected a weight from 0 to 1"));
    let hermite = tween(json!({"path_weight": 0.5, "method": "hermite"}));
    assert!(error_of(&hermite).contains("not of hermite"));

    // Smoothing takes it too.
    let varied = vary(piece["id"].as_str().unwrap(), [9.0, 10.0, 10.0], "move");
    let result = varied["result"].as_str().unwrap();
    let smooth = |weight: f64| {
        ok(post(
            "/api/smooth",
            json!({"result": result, "path_weight": weight}),
        ))
    };
    let (curve, path) = (smooth(0.0), smooth(1.0));
    assert_ne!(curve["clip"], path["clip"]);
    assert!(path["command"]
        .as_str()
        .unwrap()
        .contains("--method motion-graph --path-weight 1 "));
}

#[test]
fn paths_outside_the_corpus_roots_are_refused() {
    for path in [
        "../pieces.toml",
        "../../Cargo.toml",
        "/etc/passwd",
        "./../README.md",
        "a/../../x.bvh",
        "",
        "..\\x.bvh",
    ] {
        let reply = post("/api/piece", json!({"root": 0, "path": path}));
        assert!(
            reply.status == 403 || reply.status == 404,
            "{path}: {}",
            reply.status
        );
        error_of(&reply);
    }
    let reply = post(
        "/api/piece",
        json!({"root": 7, "path": "01_plies_first.bvh"}),
    );
    assert_eq!(reply.status, 404);

    // Links are not followed, in the listing or on the way to a file.
    let folder = tempfile::tempdir().unwrap();
    let root = folder.path().join("root");
    std::fs::create_dir(&root).unwrap();
    std::fs::copy(
        corpus_folder().join("01_plies_first.bvh"),
        root.join("kept.bvh"),
    )
    .unwrap();
    let outside = folder.path().join("outside");
    std::fs::create_dir(&outside).unwrap();
    std::fs::copy(
        corpus_folder().join("02_plies_second.bvh"),
        outside.join("secret.bvh"),
    )
    .unwrap();
    std::os::unix::fs::symlink(outside.join("secret.bvh"), root.join("link.bvh")).unwrap();
    std::os::unix::fs::symlink(&outside, root.join("linked-folder")).unwrap();
    let addr = start(vec![root.clone()]);
    let host = addr.to_string();
    let overview: Value =
        serde_json::from_slice(&request(addr, "GET", "/api/overview", &host, b"").body).unwrap();
    let listed: Vec<&str> = overview["pieces"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["path"].as_str().unwrap())
        .collect();
    assert_eq!(listed, ["kept.bvh"]);
    for path in ["link.bvh", "linked-folder/secret.bvh"] {
        let reply = request(
            addr,
            "POST",
            "/api/piece",
            &host,
            json!({"root": 0, "path": path}).to_string().as_bytes(),
        );
        assert_eq!(reply.status, 403, "{path}");
        assert!(error_of(&reply).contains("symbolic links"), "{path}");
    }
    let kept = request(
        addr,
        "POST",
        "/api/piece",
        &host,
        json!({"root": 0, "path": "kept.bvh"})
            .to_string()
            .as_bytes(),
    );
    assert_eq!(kept.status, 200);
}

#[test]
fn a_model_tweens_and_the_folder_beside_it_is_only_a_root() {
    // `--corpus model.json FOLDER`: the model tweens; the folder's clips (here an AMC
    // on a skeleton of its own) are only pieces to open. An AMC reads the ASF beside
    // it: a link there to a skeleton outside the root is refused as a link on the way
    // to a clip is; a real file there is read.
    let seeds = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/seeds");
    let folder = tempfile::tempdir().unwrap();
    let clips = choreo_tween::corpus::load_reduced(
        &[corpus_folder().join("01_plies_first.bvh")],
        &Default::default(),
    )
    .unwrap();
    let graph = MotionGraph::learn(&clips, &GraphOptions::default()).unwrap();
    let model = folder.path().join("model.json");
    std::fs::write(&model, graph.to_json().unwrap()).unwrap();
    let root = folder.path().join("root");
    let outside = folder.path().join("outside");
    std::fs::create_dir_all(root.join("takes")).unwrap();
    std::fs::create_dir(&outside).unwrap();
    std::fs::copy(
        seeds.join("amc/two_frames.amc"),
        root.join("takes/tiny_01.amc"),
    )
    .unwrap();
    std::fs::copy(seeds.join("asf/small.asf"), outside.join("tiny.asf")).unwrap();
    std::os::unix::fs::symlink(outside.join("tiny.asf"), root.join("takes/tiny.asf")).unwrap();
    let addr = start(vec![model, root.clone()]);
    let host = addr.to_string();
    let load = || {
        request(
            addr,
            "POST",
            "/api/piece",
            &host,
            json!({"root": 0, "path": "takes/tiny_01.amc"})
                .to_string()
                .as_bytes(),
        )
    };
    let refused = load();
    assert_eq!(refused.status, 403);
    let message = error_of(&refused);
    assert!(message.contains("tiny.asf"), "{message}");
    assert!(message.contains("symbolic links"), "{message}");
    std::fs::remove_file(root.join("takes/tiny.asf")).unwrap();
    std::fs::copy(seeds.join("asf/small.asf"), root.join("takes/tiny.asf")).unwrap();
    let loaded = load();
    assert_eq!(
        loaded.status,
        200,
        "{}",
        String::from_utf8_lossy(&loaded.body)
    );
}

#[test]
fn bad_uploads_and_settings_get_one_line_and_the_server_stays_up() {
    // A truncated BVH: the motion crate's message, naming the upload and a line.
    let text = std::fs::read_to_string(corpus_folder().join("01_plies_first.bvh")).unwrap();
    let truncated = &text[..text.find("MOTION").unwrap() + 20];
    let reply = post("/api/upload", json!({"name": "cut.bvh", "text": truncated}));
    assert_eq!(reply.status, 422);
    let message = error_of(&reply);
    assert!(message.starts_with("cut.bvh:"), "{message}");

    let reply = post("/api/upload", json!({"name": "take.amc", "text": "1\n"}));
    assert!(error_of(&reply).contains("needs its ASF"));
    let reply = post("/api/upload", json!({"name": "notes.txt", "text": "hello"}));
    assert!(error_of(&reply).contains("expected a motion file"));
    let addr = server();
    let reply = request(addr, "POST", "/api/upload", &addr.to_string(), b"{not json");
    assert_eq!(
        reply.status, 400,
        "a body that is not JSON is a bad request"
    );
    assert!(error_of(&reply).starts_with("request body: expected the call's JSON"));
    let reply = post("/api/piece", json!({"path": "01_plies_first.bvh"}));
    assert_eq!(reply.status, 400, "a call's JSON without its fields");
    assert!(error_of(&reply).contains("missing field `root`"));

    // Beyond the frame limit (a one-joint skeleton keeps the text small).
    let mut long = String::from("HIERARCHY\nROOT hip\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n  End Site\n  {\n    OFFSET 0 1 0\n  }\n}\nMOTION\n");
    let frames = choreo_studio::MAX_UPLOAD_FRAMES + 1;
    long.push_str(&format!("Frames: {frames}\nFrame Time: 0.01\n"));
    for _ in 0..frames {
        long.push_str("0 0 0\n");
    }
    let reply = post("/api/upload", json!({"name": "long.bvh", "text": long}));
    assert_eq!(reply.status, 413);
    assert!(error_of(&reply).contains("expected at most"));

    // A body announced beyond the limit is refused before it is read.
    let mut stream = TcpStream::connect(addr).unwrap();
    let head = format!(
        "POST /api/upload HTTP/1.1\r\nHost: {addr}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{{",
        choreo_studio::http::MAX_BODY_BYTES + 1
    );
    stream.write_all(head.as_bytes()).unwrap();
    let mut raw = Vec::new();
    let _ = stream.read_to_end(&mut raw);
    assert!(
        String::from_utf8_lossy(&raw).starts_with("HTTP/1.1 413"),
        "{}",
        String::from_utf8_lossy(&raw)
    );

    let piece = load("01_plies_first.bvh");
    let id = piece["id"].as_str().unwrap();
    for (body, expected, status) in [
        (json!({"piece": id, "system": "chua"}), "system", 422),
        (json!({"piece": id, "mapping": "closest"}), "mapping", 422),
        (json!({"piece": id, "unit": "bar"}), "unit", 422),
        (
            json!({"piece": id, "params": [1e308, 1e308, 1e308]}),
            "",
            422,
        ),
        (json!({"piece": id, "length": 0}), "length 0", 422),
        (
            json!({"piece": id, "length": -3}),
            "length: invalid value: integer `-3`, expected a whole number, 0 or more",
            400,
        ),
        (
            json!({"piece": id, "ic": [1, "x", 3]}),
            "ic[1]: invalid type: string \"x\", expected a number",
            400,
        ),
        (
            json!({"piece": id, "unit": "frame", "length": choreo_studio::MAX_RESULT_FRAMES + 1}),
            "the variation would hold 100001 frames, expected at most 100000",
            422,
        ),
        (json!({"piece": "upload:999"}), "not loaded", 404),
    ] {
        let reply = post("/api/vary", body.clone());
        assert_eq!(reply.status, status, "{body}");
        let message = error_of(&reply);
        assert!(message.contains(expected), "{body}: {message}");
    }
    // A hostile name comes back cut, not whole.
    let long = get(&format!("/api/export/{}/bvh", "r".repeat(20_000)));
    assert_eq!(long.status, 404);
    let message = error_of(&long);
    assert!(
        message.len() < 200 && message.contains("(20000 bytes)"),
        "{message}"
    );
    // Still up, still right.
    assert_eq!(get("/api/overview").status, 200);
    let upload = ok(post(
        "/api/upload",
        json!({"name": "take.bvh", "text": text}),
    ));
    assert_eq!(upload["clip"]["frames"], piece["clip"]["frames"]);
    assert_eq!(upload["command_path"], "take.bvh");
}

#[test]
fn requests_addressed_to_another_host_are_refused() {
    let addr = server();
    let reply = request(addr, "GET", "/api/overview", "studio.example.com", b"");
    assert_eq!(reply.status, 403);
    assert!(error_of(&reply).contains("Host"));
    assert_eq!(
        request(
            addr,
            "GET",
            "/api/overview",
            &format!("localhost:{}", addr.port()),
            b""
        )
        .status,
        200
    );
}

/// A POST with the headers given (and no others but Host, Content-Length and
/// Connection): its status and body.
fn post_with(addr: SocketAddr, headers: &str, body: &str) -> (u16, String) {
    let mut stream = TcpStream::connect(addr).unwrap();
    write!(
        stream,
        "POST /api/piece HTTP/1.1\r\nHost: 127.0.0.1:{}\r\n{headers}Content-Length: {}\r\nConnection: close\r\n\r\n{body}",
        addr.port(),
        body.len()
    )
    .unwrap();
    let mut raw = String::new();
    stream.read_to_string(&mut raw).unwrap();
    let status = raw.split(' ').nth(1).unwrap().parse().unwrap();
    (status, raw)
}

#[test]
fn a_page_on_another_site_cannot_start_work_here() {
    let addr = server();
    let body = r#"{"root": 0, "path": "03_plies_fifth.bvh"}"#;
    let json = "Content-Type: application/json\r\n";
    // What a form or a plain-text fetch from anywhere sends without a preflight.
    for headers in [
        "Content-Type: text/plain\r\n",
        "Content-Type: application/x-www-form-urlencoded\r\n",
        "",
    ] {
        let (status, reply) = post_with(addr, headers, body);
        assert_eq!(status, 400, "{headers}: {reply}");
        assert!(reply.contains("expected application/json"), "{reply}");
    }
    let (status, reply) = post_with(
        addr,
        &format!("Origin: http://evil.example\r\n{json}"),
        body,
    );
    assert_eq!(status, 403, "{reply}");
    assert!(
        reply.contains("Origin \\\"http://evil.example\\\": refused"),
        "{reply}"
    );
    let (status, _) = post_with(addr, &format!("Origin: null\r\n{json}"), body);
    assert_eq!(status, 403);
    // The studio's own page: its origin and JSON.
    let own = format!("Origin: http://127.0.0.1:{}\r\n{json}", addr.port());
    let (status, reply) = post_with(addr, &own, body);
    assert_eq!(status, 200, "{reply}");
    assert_eq!(post_with(addr, json, body).0, 200);
}

#[test]
fn ten_clients_at_once_get_the_answers_one_client_gets() {
    let piece = load("03_plies_fifth.bvh");
    let id = piece["id"].as_str().unwrap().to_string();
    let offsets: Vec<f64> = (0..10).map(|k| 10f64.powf(-4.0 + 0.4 * k as f64)).collect();
    let alone: Vec<Value> = offsets
        .iter()
        .map(|o| vary(&id, [10.0 - o, 10.0, 10.0], "frame")["map"].clone())
        .collect();
    let threads: Vec<_> = offsets
        .iter()
        .map(|&o| {
            let id = id.clone();
            std::thread::spawn(move || {
                (0..3)
                    .map(|_| vary(&id, [10.0 - o, 10.0, 10.0], "frame")["map"].clone())
                    .collect::<Vec<_>>()
            })
        })
        .collect();
    for (k, thread) in threads.into_iter().enumerate() {
        for map in thread.join().unwrap() {
            assert_eq!(map, alone[k], "client {k}");
        }
    }
    // The offsets differ, and so do their variations.
    assert_ne!(alone[0]["chosen"], alone[9]["chosen"]);
}

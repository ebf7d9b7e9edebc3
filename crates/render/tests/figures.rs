//! Pixel checks of every figure: none is blank, each looks as its data says, and a
//! stick figure's joints land where forward kinematics puts them.
//!
//! Set `CHOREO_FIGURE_DIR` to also save each rendered figure there for a look.

use choreo_motion::{global_positions, synthetic, Pose, Side};
use choreo_render::angles::{AngleCurve, AnglePanel, AngleTracesFigure, CurveKind};
use choreo_render::anim::{AnimatedClip, Animation};
use choreo_render::attractor::{AttractorFigure, LabelledState};
use choreo_render::filmstrip::{evenly_spaced, FilmPanel, Filmstrip};
use choreo_render::graph::{GraphEdge, GraphLayout, GraphNode, TransitionGraphFigure};
use choreo_render::map::VariationMapFigure;
use choreo_render::palette::{BOUNDARY_COLOUR, SERIES_COLOURS};
use choreo_render::stick::{side_colour, PoseFigure, StickPose, View};
use choreo_render::*;
use glam::{DQuat, DVec3};

const WHITE: [u8; 3] = [255, 255, 255];

fn rgb(colour: plotters::style::RGBColor) -> [u8; 3] {
    [colour.0, colour.1, colour.2]
}

/// Renders a figure as pixels, checks it is not blank, and saves it when asked.
fn rendered<F: Figure>(figure: &F, name: &str) -> RgbImage {
    let image = render_rgb(figure).unwrap();
    let inked = image.count_unlike(WHITE);
    let total = (image.width * image.height) as usize;
    assert!(
        inked > total / 200,
        "{name}: only {inked} of {total} pixels are drawn"
    );
    if let Ok(dir) = std::env::var("CHOREO_FIGURE_DIR") {
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(format!("{dir}/{name}.png"), image.to_png().unwrap()).unwrap();
        std::fs::write(format!("{dir}/{name}.svg"), render_svg(figure).unwrap()).unwrap();
    }
    image
}

fn lorenz(start: [f64; 3], steps: usize) -> Vec<[f64; 3]> {
    let (sigma, rho, beta, h) = (10.0, 28.0, 8.0 / 3.0, 0.01);
    let f = |s: [f64; 3]| {
        [
            sigma * (s[1] - s[0]),
            s[0] * (rho - s[2]) - s[1],
            s[0] * s[1] - beta * s[2],
        ]
    };
    let mut s = start;
    let mut out = vec![s];
    for _ in 0..steps {
        let k1 = f(s);
        let k2 = f(std::array::from_fn(|i| s[i] + h / 2.0 * k1[i]));
        let k3 = f(std::array::from_fn(|i| s[i] + h / 2.0 * k2[i]));
        let k4 = f(std::array::from_fn(|i| s[i] + h * k3[i]));
        s = std::array::from_fn(|i| s[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        out.push(s);
    }
    out
}

#[test]
fn joints_land_where_forward_kinematics_puts_them() {
    let skeleton = synthetic::skeleton();
    let mut pose = Pose::rest(&skeleton);
    // Left arm straight out to the side, right forearm up, left knee bent forward.
    pose.rotations[skeleton.index_of("l_shoulder").unwrap()] =
        DQuat::from_rotation_z(std::f64::consts::FRAC_PI_2);
    pose.rotations[skeleton.index_of("r_elbow").unwrap()] =
        DQuat::from_rotation_z(-std::f64::consts::FRAC_PI_2);
    pose.rotations[skeleton.index_of("l_knee").unwrap()] = DQuat::from_rotation_x(0.8);
    let world = global_positions(&skeleton, &pose);
    // The left wrist is where the arm's lengths put it: out along +X at shoulder height.
    let l_shoulder = world[skeleton.index_of("l_shoulder").unwrap()];
    let l_wrist = world[skeleton.index_of("l_wrist").unwrap()];
    assert!((l_wrist - (l_shoulder + DVec3::new(53.0, 0.0, 0.0))).length() < 1e-9);

    for view in [View::FRONT, View::SIDE, View::OBLIQUE] {
        let figure = PoseFigure::new(
            "test pose",
            StickPose::from_pose(&skeleton, &pose),
            vec![view],
        );
        let image = rendered(
            &figure,
            &format!("pose_{}", view.name().replace([' ', ',', '°'], "")),
        );
        let pixels = &figure.joint_pixels()[0];
        // Each joint's dot is drawn in its side's colour at its projected pixel, unless a
        // nearer joint's dot covers it (joints that project within a dot's width).
        let mut checked = 0;
        for (j, joint) in skeleton.joints().iter().enumerate() {
            let covered = (0..skeleton.len()).any(|k| {
                k != j
                    && (pixels[k].0 - pixels[j].0).abs() <= 6
                    && (pixels[k].1 - pixels[j].1).abs() <= 6
            });
            if covered {
                continue;
            }
            let expected = rgb(side_colour(choreo_motion::side_of(&joint.name)));
            assert_eq!(
                image.pixel(pixels[j].0, pixels[j].1),
                Some(expected),
                "{} in {}",
                joint.name,
                view.name()
            );
            checked += 1;
        }
        assert!(
            checked >= 8,
            "only {checked} joints were visible in {}",
            view.name()
        );
        // Pixels are one similarity transform of the projected FK positions: equal scale
        // on both axes, y flipped.
        let (right, up, _) = view.basis();
        let root = world[0];
        let (p0, p_head) = (pixels[0], pixels[skeleton.index_of("head").unwrap()]);
        let scale = (p0.1 - p_head.1) as f64 / (world[5] - root).dot(up);
        for (j, p) in world.iter().enumerate() {
            let expected_x = p0.0 as f64 + (*p - root).dot(right) * scale;
            let expected_y = p0.1 as f64 - (*p - root).dot(up) * scale;
            assert!(
                (pixels[j].0 as f64 - expected_x).abs() <= 1.5,
                "x of joint {j}"
            );
            assert!(
                (pixels[j].1 as f64 - expected_y).abs() <= 1.5,
                "y of joint {j}"
            );
        }
    }
}

#[test]
fn front_view_shows_the_left_side_on_the_right_of_the_picture() {
    let skeleton = synthetic::skeleton();
    let pose = Pose::rest(&skeleton);
    let figure = PoseFigure::new(
        "rest",
        StickPose::from_pose(&skeleton, &pose),
        vec![View::FRONT],
    );
    let pixels = &figure.joint_pixels()[0];
    let (l, r) = (
        skeleton.index_of("l_wrist").unwrap(),
        skeleton.index_of("r_wrist").unwrap(),
    );
    // Facing the camera, the figure's left hand is on the viewer's right.
    assert!(pixels[l].0 > pixels[r].0);
    // The head is above the feet.
    assert!(
        pixels[skeleton.index_of("head").unwrap()].1
            < pixels[skeleton.index_of("l_ankle").unwrap()].1
    );
}

#[test]
fn both_sides_are_drawn_in_their_colours() {
    let skeleton = synthetic::skeleton();
    let pose = synthetic::walking_pose(&skeleton, 3.0, 0.0);
    let figure = PoseFigure::new(
        "walk",
        StickPose::from_pose(&skeleton, &pose),
        vec![View::FRONT, View::SIDE, View::TOP],
    );
    let image = rendered(&figure, "pose_three_views");
    for side in [Side::Left, Side::Right, Side::Centre] {
        let count = image.count_of(rgb(side_colour(side)));
        assert!(count > 300, "{side:?}: {count} pixels");
    }
}

#[test]
fn filmstrip_has_every_panel_and_one_scale() {
    let clip = synthetic::walking_clip(40, 0.0);
    let poses = StickPose::from_clip(&clip);
    let frames = FilmPanel::numbered(poses[5..17].to_vec());
    let panel = |i: usize, name: &str| FilmPanel {
        pose: poses[i].clone(),
        caption: format!("{name} (frame {})", i + 1),
    };
    let strip = Filmstrip::tween(
        "A tween between two postures",
        panel(4, "A"),
        panel(17, "B"),
        frames,
    );
    let image = rendered(&strip, "filmstrip");
    // Twelve frames at most eight a line: two full lines of six, no orphan panels.
    assert_eq!(strip.columns_used(), 6);
    assert_eq!(image.width, 16 * 2 + 6 * 180);

    let raw: Vec<FilmPanel> = (10..20)
        .map(|i| FilmPanel {
            pose: poses[if i < 15 { i } else { i + 15 }].clone(),
            caption: format!("{}", i + 1),
        })
        .collect();
    let smoothed: Vec<FilmPanel> = (10..20)
        .map(|i| FilmPanel {
            pose: poses[i + (i >= 15) as usize * 3].clone(),
            caption: format!("{}", i + 1),
        })
        .collect();
    let boundary = Filmstrip::boundary("Around boundary 1", (raw, Some(4)), (smoothed, Some(4)));
    let image = rendered(&boundary, "filmstrip_boundary");
    assert!(image.count_of(rgb(BOUNDARY_COLOUR)) > 50);
}

#[test]
fn attractor_shows_both_trajectories_and_units() {
    let reference = lorenz([1.0, 1.0, 1.0], 3000);
    let variation = lorenz([0.999, 1.0, 1.0], 3000);
    let units = (0..40)
        .map(|i| LabelledState {
            unit: i,
            state: reference[i * 75],
        })
        .collect();
    let figure = AttractorFigure::new(
        "Lorenz attractor (σ=10, r=28, b=8/3)",
        reference,
        variation.clone(),
        units,
    );
    let mut figure = figure;
    figure.variation_samples = variation.iter().step_by(60).copied().collect();
    let image = rendered(&figure, "attractor");
    // The samples stand out from the orange line in their own colour.
    let sample = rgb(choreo_render::attractor::SAMPLE_COLOUR);
    assert!(
        image.count_of(sample) > 200,
        "samples: {}",
        image.count_of(sample)
    );
    // Each state variable names its axis on the 3-D panel as on the planes: x on the
    // x-y and x-z planes and the box, and so on.
    let svg = render_svg(&figure).unwrap();
    for name in ["x", "y", "z"] {
        let labels = svg.matches(&format!(">\n{name}\n</text>")).count();
        assert_eq!(labels, 3, "axis {name} is named {labels} times");
    }
    let orange = image
        .pixels
        .chunks_exact(3)
        .filter(|p| p[0] > 200 && p[1] > 120 && p[1] < 200 && p[2] < 120)
        .count();
    assert!(orange > 2000, "variation trajectory: {orange} pixels");
}

#[test]
fn map_shows_runs_and_boundaries() {
    let mut sources: Vec<usize> = (0..30).collect();
    sources.extend(50..70);
    sources.extend(10..25);
    sources.extend([80, 80, 81, 82, 5, 6, 7, 8, 9, 60, 61, 62]);
    let figure = VariationMapFigure::new("Variation map", sources, 90);
    assert_eq!(figure.boundaries, vec![30, 50, 65, 66, 69, 74]);
    assert_eq!(figure.runs().len(), 7);
    let image = rendered(&figure, "map");
    assert!(image.count_of(rgb(SERIES_COLOURS[0])) > 200);
    assert!(image.count_of(rgb(SERIES_COLOURS[1])) > 200);
}

#[test]
fn angle_traces_show_raw_and_smoothed() {
    let raw: Vec<f64> = (0..120)
        .map(|i| {
            if i < 60 {
                20.0 + i as f64 * 0.3
            } else {
                -30.0 + (i as f64 * 0.1).sin() * 5.0
            }
        })
        .collect();
    let smoothed: Vec<f64> = (0..120)
        .map(|i| {
            let t = ((i as f64 - 50.0) / 20.0).clamp(0.0, 1.0);
            let s = t * t * (3.0 - 2.0 * t);
            raw[i.min(50)] * (1.0 - s) + raw[i.max(70)] * s
        })
        .collect();
    let panel = |joint: &str| AnglePanel {
        joint: joint.into(),
        curves: vec![
            AngleCurve {
                label: "Z".into(),
                degrees: raw.clone(),
                colour: 0,
                kind: CurveKind::Raw,
            },
            AngleCurve {
                label: "Z".into(),
                degrees: smoothed.clone(),
                colour: 0,
                kind: CurveKind::Smoothed,
            },
            AngleCurve {
                label: "X".into(),
                degrees: raw.iter().map(|d| d * 0.5 + 10.0).collect(),
                colour: 1,
                kind: CurveKind::Smoothed,
            },
        ],
    };
    let mut figure = AngleTracesFigure::new(
        "Joint angles",
        1.0 / 30.0,
        vec![panel("l_knee"), panel("r_elbow")],
    );
    figure.boundaries_s = vec![2.0];
    let image = rendered(&figure, "angles");
    assert!(image.count_of(rgb(SERIES_COLOURS[0])) > 300);
}

#[test]
fn transition_graph_places_every_state() {
    // Two chains of states joined at one node, with a few back edges and loops.
    let nodes: Vec<GraphNode> = (0..24)
        .map(|i| GraphNode {
            label: format!("{i}"),
            point: Some([
                (i as f64 * 0.3).cos() * (i as f64 * 0.05),
                (i as f64 * 0.3).sin() * 0.4,
                i as f64 * 0.02,
            ]),
            visits: 1.0 + (i % 5) as f64,
        })
        .collect();
    let mut edges = Vec::new();
    for i in 0..11 {
        edges.push(GraphEdge {
            from: i,
            to: i + 1,
            probability: 0.6,
        });
        edges.push(GraphEdge {
            from: i + 12,
            to: i + 13,
            probability: 0.3,
        });
        edges.push(GraphEdge {
            from: i,
            to: i,
            probability: 0.3,
        });
    }
    edges.push(GraphEdge {
        from: 5,
        to: 17,
        probability: 0.1,
    });
    edges.push(GraphEdge {
        from: 17,
        to: 5,
        probability: 0.05,
    });
    edges.push(GraphEdge {
        from: 9,
        to: 3,
        probability: 0.1,
    });
    let mut figure = TransitionGraphFigure::new(
        "Joint transition graph: l_knee",
        nodes.clone(),
        edges.clone(),
    );
    let positions = figure.positions();
    // The same states and transitions give the same layout in a figure built anew.
    let rebuilt = TransitionGraphFigure::new("another title", nodes.clone(), edges.clone());
    assert_eq!(positions, rebuilt.positions());
    // States without points start from seeded positions: one seed, one layout
    // (figures built apart); another seed, another layout.
    let pointless: Vec<GraphNode> = nodes
        .iter()
        .map(|node| GraphNode {
            point: None,
            ..node.clone()
        })
        .collect();
    let seeded = |seed| {
        let mut figure = TransitionGraphFigure::new("seeded", pointless.clone(), edges.clone());
        figure.layout = GraphLayout::Force {
            seed,
            iterations: 300,
        };
        figure.positions()
    };
    assert_eq!(seeded(3), seeded(3));
    assert_ne!(seeded(3), seeded(4));
    // Nodes apart from one another.
    for a in 0..positions.len() {
        for b in a + 1..positions.len() {
            let d = ((positions[a].0 - positions[b].0).powi(2)
                + (positions[a].1 - positions[b].1).powi(2))
            .sqrt();
            assert!(d > 0.02, "states {a} and {b} overlap: {d}");
        }
    }
    rendered(&figure, "graph_force");
    figure.layout = GraphLayout::Projection;
    rendered(&figure, "graph_projection");
    let bad = TransitionGraphFigure::new(
        "bad",
        nodes,
        vec![GraphEdge {
            from: 0,
            to: 99,
            probability: 1.0,
        }],
    );
    assert!(render_png(&bad).unwrap_err().to_string().contains("99"));
}

#[test]
fn a_hinge_joints_states_on_one_line_are_laid_out_apart() {
    // A knee's states differ by one angle: their log maps lie on the X axis, some
    // closer than a node's width.
    let angles = [
        0.0, 0.02, 0.2, 0.21, 0.22, 0.5, 0.9, 0.91, 1.3, 1.6, 1.61, 2.0,
    ];
    let nodes: Vec<GraphNode> = angles
        .iter()
        .enumerate()
        .map(|(i, &a)| GraphNode {
            label: format!("{i}"),
            point: Some([a, 0.0, 0.0]),
            visits: 1.0 + i as f64,
        })
        .collect();
    let edges: Vec<GraphEdge> = (0..angles.len() - 1)
        .map(|i| GraphEdge {
            from: i,
            to: i + 1,
            probability: 0.5,
        })
        .collect();
    let mut figure = TransitionGraphFigure::new("knee", nodes, edges);
    figure.layout = GraphLayout::Projection;
    assert!(figure.states_on_a_line());
    let positions = figure.positions();
    // Along the line in the states' order, and no two nodes on one another.
    for pair in positions.windows(2) {
        assert!(pair[0].0 <= pair[1].0 + 1e-12, "{positions:?}");
    }
    for a in 0..positions.len() {
        for b in a + 1..positions.len() {
            let d = ((positions[a].0 - positions[b].0).powi(2)
                + (positions[a].1 - positions[b].1).powi(2))
            .sqrt();
            assert!(d > 0.05, "states {a} and {b} overlap: {d}");
        }
    }
    rendered(&figure, "graph_on_a_line");
}

#[test]
fn a_smoothed_trace_is_drawn_on_the_raw_traces_turn() {
    let raw = vec![170.0, 179.0, 190.0, 540.0, 545.0];
    let mut smoothed = vec![170.0, -179.0, -165.0, 175.0, -170.0];
    choreo_render::angles::unwrap_to(&mut smoothed, &raw);
    assert_eq!(smoothed, vec![170.0, 181.0, 195.0, 535.0, 550.0]);
}

#[test]
fn one_frame_between_start_and_end_keeps_their_captions_apart() {
    let skeleton = synthetic::skeleton();
    let pose = StickPose::from_pose(&skeleton, &Pose::rest(&skeleton));
    let panel = |caption: &str| FilmPanel {
        pose: pose.clone(),
        caption: caption.into(),
    };
    let strip = Filmstrip::tween(
        "one between",
        panel("start: frame 100 · 1.67 s"),
        panel("end: frame 200 · 3.33 s"),
        vec![panel("150 · 2.50 s")],
    );
    // Start and end with a panel's width between them.
    assert_eq!(strip.columns_used(), 3);
    let pixels = strip.joint_pixels();
    let (start, end) = (&pixels[0][0].rect, &pixels[0][1].rect);
    assert!(
        end[0] - start[2] >= strip.panel.0 as i32,
        "{start:?} {end:?}"
    );
    rendered(&strip, "filmstrip_one_between");
}

#[test]
fn measures_are_a_grid_with_units_and_one_decade_format() {
    use choreo_render::measures::*;
    let panel = |measure: &str| MeasurePanel {
        measure: measure.into(),
        y_label: format!("{measure} (z-score)"),
        curves: vec![MeasureCurve {
            label: "chaos, raw".into(),
            colour: 0,
            dashed: false,
            points: vec![(1e-3, 1.0), (3e-3, 2.0), (1e-2, 1.5), (1e-1, 3.0)],
        }],
        references: vec![],
    };
    let figure = MeasuresFigure::new(
        "measures",
        "initial-condition offset",
        vec![MeasureRow {
            label: "lorenz, move".into(),
            panels: ["FID_k", "FID_g", "Div_k", "Div_g", "PFC", "jump"]
                .map(panel)
                .to_vec(),
        }],
    );
    // Two lines of three panels: no wider than 1.9 times its height.
    let (width, height) = figure.size();
    assert!(
        width < 1500 && (width as f64) < 1.9 * height as f64,
        "{width}x{height}"
    );
    let svg = render_svg(&figure).unwrap();
    // Each panel's y axis says its measure and unit.
    for measure in ["FID_k", "PFC", "jump"] {
        assert!(svg.contains(&format!("{measure} (z-score)")), "{measure}");
    }
    // Whole decades only, all written as powers of ten (no 0.003 beside 1e-2).
    for label in ["10⁻³", "10⁻²", "10⁻¹"] {
        assert_eq!(
            svg.matches(&format!(">\n{label}\n</text>")).count(),
            6,
            "{label}"
        );
    }
    assert!(
        !svg.contains(">\n0.003\n<") && !svg.contains("\n1e-"),
        "mixed formats"
    );
    assert_eq!(decade(-3.0), "10⁻³");
    assert_eq!(decade(0.0), "1");
    rendered(&figure, "measures");
}

#[test]
fn animation_is_a_looping_gif_with_one_frame_per_step() {
    let clip = synthetic::walking_clip(30, 0.0);
    let poses = StickPose::from_clip(&clip);
    let mut animation = Animation::new(
        "walk: raw and smoothed",
        vec![
            AnimatedClip {
                label: "raw".into(),
                frames: poses.clone(),
            },
            AnimatedClip {
                label: "smoothed".into(),
                frames: poses[..20].to_vec(),
            },
        ],
        clip.frame_time,
    );
    animation.max_fps = 15.0;
    assert_eq!(animation.stride(), 2);
    let bytes = animation.render_gif().unwrap();
    assert_eq!(&bytes[..6], b"GIF89a");
    // Same input, same bytes.
    assert_eq!(bytes, animation.render_gif().unwrap());
    let frame = rendered(&animation.frame(10), "anim_frame");
    assert_eq!(frame.width, 2 * animation.panel.0);
    let mut decoder = gif::DecodeOptions::new();
    decoder.set_color_output(gif::ColorOutput::RGBA);
    let mut reader = decoder.read_info(bytes.as_slice()).unwrap();
    // Whole centiseconds that add up to the clip's time: 2 frames of 1/30 s each
    // step, 6.67 cs, as 7, 7, 6, ... (not 7 every time, 5 % slow).
    let mut delays = Vec::new();
    while let Some(f) = reader.read_next_frame().unwrap() {
        delays.push(f.delay);
    }
    assert_eq!(delays.len(), 15);
    assert!(delays.iter().all(|&d| d == 6 || d == 7), "{delays:?}");
    let played: u32 = delays.iter().map(|&d| d as u32).sum();
    let expected = 15.0 * 2.0 * clip.frame_time * 100.0;
    assert!(
        (played as f64 - expected).abs() <= 1.0,
        "{played} cs against {expected}"
    );
    if let Ok(dir) = std::env::var("CHOREO_FIGURE_DIR") {
        std::fs::write(format!("{dir}/anim.gif"), &bytes).unwrap();
    }
}

#[test]
fn bad_data_is_an_error_not_a_panic() {
    let skeleton = synthetic::skeleton();
    let mut pose = StickPose::from_pose(&skeleton, &Pose::rest(&skeleton));
    pose.joints[3].x = f64::NAN;
    let figure = PoseFigure::new("nan", pose, vec![View::FRONT]);
    assert!(render_png(&figure).is_err());
    assert!(render_png(&VariationMapFigure::new("empty", vec![], 0)).is_err());
    assert!(render(&VariationMapFigure::new("m", vec![0, 1], 2), Format::Gif).is_err());
}

#[test]
fn svg_and_png_come_from_the_same_drawing() {
    let figure = VariationMapFigure::new("Variation map", vec![0, 1, 2, 7, 8, 3], 9);
    let svg = render_svg(&figure).unwrap();
    assert!(
        svg.starts_with("<svg")
            && svg.contains("Variation map")
            && svg.contains("font-family=\"sans-serif\"")
    );
    // The output's extension picks the format, whatever its case.
    let png = render_for_path(&figure, std::path::Path::new("out.PNG")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(png, render_png(&figure).unwrap());
    assert_eq!(
        render_for_path(&figure, std::path::Path::new("out.svg")).unwrap(),
        svg.as_bytes()
    );
    // One drawing: the same size, and every colour the SVG draws with is in the PNG's
    // pixels (the boundaries' red and the runs' colours included).
    let image = render_rgb(&figure).unwrap();
    let (width, height) = figure.size();
    assert_eq!((image.width, image.height), (width, height));
    assert!(
        svg.contains(&format!("width=\"{width}\""))
            && svg.contains(&format!("height=\"{height}\"")),
        "{}",
        &svg[..200]
    );
    let mut svg_colours: Vec<[u8; 3]> = svg
        .match_indices("=\"#")
        .filter_map(|(at, _)| {
            let hex = svg.get(at + 3..at + 9)?;
            let value = u32::from_str_radix(hex, 16).ok()?;
            Some([(value >> 16) as u8, (value >> 8) as u8, value as u8])
        })
        .collect();
    svg_colours.sort();
    svg_colours.dedup();
    assert!(
        svg_colours.contains(&rgb(BOUNDARY_COLOUR)),
        "{svg_colours:?}"
    );
    assert!(svg_colours.len() >= 4, "{svg_colours:?}");
    let png_colours: std::collections::HashSet<[u8; 3]> = image
        .pixels
        .chunks_exact(3)
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    for colour in &svg_colours {
        assert!(
            png_colours.contains(colour),
            "the SVG draws with {colour:?}, the PNG has no pixel of it"
        );
    }
}

/// Every frame of a real take, as stick figures (CMU subject 5's BVH export).
fn real_take(mocap: &std::path::Path, name: &str) -> (choreo_motion::Clip, Vec<StickPose>) {
    let options = choreo_motion::load::LoadOptions::default();
    let clip = choreo_motion::load::load_clip(&mocap.join(name), &options).unwrap();
    let poses = StickPose::from_clip(&clip);
    (clip, poses)
}

fn inside(point: (i32, i32), [left, top, right, bottom]: [i32; 4]) -> bool {
    point.0 >= left && point.0 < right && point.1 >= top && point.1 < bottom
}

#[test]
fn a_gif_of_a_real_take_keeps_every_joint_inside_its_panel() {
    let mocap = choreo_motion::require_mocap!();
    // 05_02 (arms swept overhead, travel across the floor), every fourth frame.
    let (clip, poses) = real_take(&mocap, "cmu-ballet/05_02.amc");
    let frames: Vec<StickPose> = poses.into_iter().step_by(4).collect();
    for view in [View::OBLIQUE, View::FRONT, View::TOP] {
        let mut animation = Animation::new(
            "05_02",
            vec![AnimatedClip {
                label: "05_02".into(),
                frames: frames.clone(),
            }],
            clip.frame_time * 4.0,
        );
        animation.view = view;
        let panel = [0, 0, animation.panel.0 as i32, animation.panel.1 as i32];
        for (frame, points) in animation.panel_pixels()[0].iter().enumerate() {
            for &point in points {
                assert!(
                    inside(point, panel),
                    "{} view, frame {frame}: a joint at {point:?} outside the {:?} panel",
                    view.name(),
                    animation.panel
                );
            }
        }
    }
}

#[test]
fn a_top_view_filmstrip_of_a_walk_shows_its_travel_on_one_floor_frame() {
    let mocap = choreo_motion::require_mocap!();
    // 05_01 is a walk: the root travels across the floor.
    let (_, poses) = real_take(&mocap, "cmu-ballet/05_01.amc");
    let picked: Vec<StickPose> = (0..8)
        .map(|k| poses[k * (poses.len() - 1) / 7].clone())
        .collect();
    let strip_in = |view: View| {
        let mut strip = Filmstrip::tween(
            "walk",
            FilmPanel {
                pose: picked[0].clone(),
                caption: "start".into(),
            },
            FilmPanel {
                pose: picked[7].clone(),
                caption: "end".into(),
            },
            FilmPanel::numbered(picked[1..7].to_vec()),
        );
        strip.view = view;
        strip
    };
    // The root's place within its panel, for each frame panel.
    let root_in_panel = |strip: &Filmstrip| -> Vec<(i32, i32)> {
        let pixels = strip.joint_pixels();
        for row in &pixels {
            for panel in row {
                for &point in &panel.points {
                    assert!(
                        inside(point, panel.rect),
                        "{point:?} outside {:?}",
                        panel.rect
                    );
                }
            }
        }
        pixels[1]
            .iter()
            .map(|p| (p.points[0].0 - p.rect[0], p.points[0].1 - p.rect[1]))
            .collect()
    };
    let top = root_in_panel(&strip_in(View::TOP));
    let travel = top
        .iter()
        .map(|p| (((p.0 - top[0].0).pow(2) + (p.1 - top[0].1).pow(2)) as f64).sqrt())
        .fold(0.0, f64::max);
    assert!(
        travel > 40.0,
        "the root moved only {travel:.0} px across the top views"
    );
    // From the side, each panel is centred on its root horizontally.
    let oblique = root_in_panel(&strip_in(View::OBLIQUE));
    assert!(
        oblique.iter().all(|p| (p.0 - oblique[0].0).abs() <= 1),
        "{oblique:?}"
    );
    let image = rendered(&strip_in(View::TOP), "filmstrip_top");
    assert!(image.width > 0);
}

#[test]
fn shown_frames_are_evenly_spaced_around_a_boundary_and_within_the_clip() {
    assert_eq!(evenly_spaced(15, 16), (0..15).collect::<Vec<_>>());
    assert_eq!(evenly_spaced(10, 4), vec![1, 3, 6, 8]);
    assert_eq!(evenly_spaced(10, 0), vec![5]);
    let clip = synthetic::walking_clip(40, 0.0);
    let captions = |(panels, after): (Vec<FilmPanel>, Option<usize>)| {
        let captions: Vec<String> = panels.into_iter().map(|p| p.caption).collect();
        (captions.join(" "), after)
    };
    let caption = |i: usize| i.to_string();
    assert_eq!(
        captions(FilmPanel::around_boundary(&clip, 3, 5, caption)),
        ("0 1 2 3 4 5 6 7".to_string(), Some(2))
    );
    assert_eq!(
        captions(FilmPanel::around_boundary(&clip, 38, 2, caption)),
        ("36 37 38 39".to_string(), Some(1))
    );
    assert_eq!(Animation::window(100, 0.1, 2.0, Some(95)), 80..100);
    assert_eq!(Animation::window(100, 0.1, 2.0, None), 40..60);
    assert_eq!(Animation::window(5, 0.1, 2.0, Some(2)), 0..5);
    assert_eq!(Animation::window(0, 0.1, 2.0, None), 0..0);
}

#[test]
fn a_bandai_namco_take_is_drawn_without_its_floor_root_and_with_both_sides() {
    let mocap = choreo_motion::require_mocap!();
    // Its joint_Root stays at the origin while the hips, translated under it, walk away.
    let (clip, poses) = real_take(&mocap, "bandai-namco-1/data/dataset-1_walk_normal_001.bvh");
    let last = clip.frames() - 1;
    let height = clip.body_size();
    let spread = |points: &[DVec3]| {
        let (lo, hi) = points.iter().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        );
        (hi - lo).with_y(0.0).length()
    };
    // Every joint of the file, the floor root among them, spans the walk's travel.
    let all = global_positions(&clip.skeleton, &clip.poses[last]);
    assert!(
        spread(&all) > 2.0 * height,
        "{} against {height}",
        spread(&all)
    );
    // The figure is the body alone: one joint fewer, a body's width on the floor.
    let figure = &poses[last];
    assert_eq!(figure.joints.len(), clip.skeleton.len() - 1);
    assert!(
        spread(&figure.joints) < height,
        "{} against {height}",
        spread(&figure.joints)
    );
    // Each limb joint is drawn on its side (LowerLeg_L too, which reads as "lower").
    let names: Vec<&str> = clip.skeleton.joints()[1..]
        .iter()
        .map(|j| j.name.as_str())
        .collect();
    for (name, side) in names.iter().zip(&figure.sides) {
        let expected = if name.ends_with("_L") {
            Side::Left
        } else if name.ends_with("_R") {
            Side::Right
        } else {
            Side::Centre
        };
        assert_eq!(*side, expected, "{name}");
    }
    assert_eq!(figure.sides.iter().filter(|s| **s == Side::Left).count(), 8);
}

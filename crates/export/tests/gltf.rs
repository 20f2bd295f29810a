//! Every export read back with the `gltf` crate, and opened in the Khronos validator.

use std::path::{Path, PathBuf};
use std::process::Command;

use base64::Engine as _;
use export::{BoltStyle, Export, ExportError, Format};
use glam::Vec3;
use lightning::{Bolt, Segment};

/// A document and its buffer, from either encoding.
fn read(bytes: &[u8]) -> (gltf::Document, Vec<u8>) {
    let gltf = gltf::Gltf::from_slice(bytes).expect("the export parses as glTF");
    let blob = match gltf.blob.clone() {
        Some(blob) => blob,
        None => {
            let buffer = gltf.buffers().next().expect("one buffer");
            let gltf::buffer::Source::Uri(uri) = buffer.source() else {
                panic!("a .gltf export embeds its buffer");
            };
            let data = uri
                .strip_prefix("data:application/octet-stream;base64,")
                .expect("a base64 data URI");
            base64::engine::general_purpose::STANDARD
                .decode(data)
                .unwrap()
        }
    };
    (gltf.document, blob)
}

/// The triangle meshes of the nodes named `name`, as the mesh crate's type.
fn triangles(doc: &gltf::Document, blob: &[u8], name: &str) -> Vec<mesh::Mesh> {
    doc.nodes()
        .filter(|n| n.name() == Some(name))
        .filter_map(|n| n.mesh())
        .flat_map(|m| m.primitives().collect::<Vec<_>>())
        .filter(|p| p.mode() == gltf::mesh::Mode::Triangles)
        .map(|p| {
            let r = p.reader(|_| Some(blob));
            let positions: Vec<[f32; 3]> = r.read_positions().unwrap().collect();
            let normals: Vec<[f32; 3]> = r.read_normals().unwrap().collect();
            mesh::Mesh {
                vertices: positions
                    .into_iter()
                    .zip(normals)
                    .map(|(position, normal)| mesh::Vertex { position, normal })
                    .collect(),
                indices: r.read_indices().unwrap().into_u32().collect(),
            }
        })
        .collect()
}

fn branching(seed: u64) -> Bolt {
    lightning::branching(&lightning::BranchingParams::default(), seed).unwrap()
}

fn export_bolt(bolt: &Bolt, style: &BoltStyle, format: Format) -> Vec<u8> {
    let mut e = Export::new();
    e.bolt("bolt", bolt, style).unwrap();
    e.finish(format).unwrap()
}

/// What the mesh crate makes of the bolt's chains, all in one mesh.
fn expected_tubes(bolt: &Bolt, sides: u32, radius: fn(f32) -> f32) -> mesh::Mesh {
    let mut all = mesh::Mesh::default();
    for chain in export::chains(bolt, radius) {
        all.append(mesh::tube(&chain.points, &chain.radii, sides).unwrap().mesh);
    }
    all
}

#[test]
fn a_bolt_reads_back_with_the_tubes_the_mesh_crate_made() {
    for (bolt, format) in [
        (branching(3), Format::Glb),
        (branching(4), Format::Gltf),
        (
            lightning::paper(&lightning::PaperParams::default(), 1).unwrap(),
            Format::Glb,
        ),
    ] {
        let (doc, blob) = read(&export_bolt(&bolt, &BoltStyle::default(), format));
        let got = triangles(&doc, &blob, "bolt channel");
        assert_eq!(got.len(), 1);
        let want = expected_tubes(&bolt, 8, |r| r);
        assert_eq!(got[0].vertices.len(), want.vertices.len());
        assert_eq!(got[0].triangle_count(), want.triangle_count());
        assert_eq!(got[0], want);
        assert!(got[0].is_watertight(), "every tube is closed");
        wound_outward(&got[0]);
    }
}

/// Each triangle's winding agrees with its vertices' normals (counter-clockwise seen
/// from outside).
fn wound_outward(mesh: &mesh::Mesh) {
    for t in 0..mesh.triangle_count() {
        let [a, b, c] = mesh.triangle(t);
        let n: Vec3 = (0..3)
            .map(|k| Vec3::from(mesh.vertices[mesh.indices[3 * t + k] as usize].normal))
            .sum();
        assert!((b - a).cross(c - a).dot(n) > 0.0, "triangle {t} faces in");
    }
}

#[test]
fn side_normals_point_away_from_the_segment_and_the_radius_holds() {
    let radius = 0.05;
    let bolt = Bolt {
        segments: vec![Segment {
            start: Vec3::ZERO,
            end: Vec3::new(0.0, 0.0, 2.0),
            depth: 0,
            radius,
            parent: None,
        }],
    };
    for sides in [3, 8, 24] {
        let style = BoltStyle {
            sides,
            ..BoltStyle::default()
        };
        let (doc, blob) = read(&export_bolt(&bolt, &style, Format::Glb));
        let tube = &triangles(&doc, &blob, "bolt channel")[0];
        let mut sides_seen = 0;
        for v in &tube.vertices {
            let p = Vec3::from(v.position);
            let n = Vec3::from(v.normal);
            if n.z.abs() < 1e-6 {
                let radial = Vec3::new(p.x, p.y, 0.0);
                assert!(
                    (radial.length() - radius).abs() < 1e-6,
                    "vertex on the circle"
                );
                assert!(radial.normalize().dot(n) > 0.999, "normal outward");
                sides_seen += 1;
            }
        }
        assert_eq!(sides_seen, 2 * sides as usize);
        // Between vertices the polygon's edge is inside the circle by at most the
        // polygon's error, r (1 - cos(pi / sides)).
        let error = radius * (1.0 - (std::f32::consts::PI / sides as f32).cos());
        let on_circle = |p: Vec3| (Vec3::new(p.x, p.y, 0.0).length() - radius).abs() < 1e-6;
        for t in 0..tube.triangle_count() {
            let corners = tube.triangle(t);
            for k in 0..3 {
                let (a, b) = (corners[k], corners[(k + 1) % 3]);
                if on_circle(a) && on_circle(b) && (a.z - b.z).abs() < 1e-6 {
                    let mid = 0.5 * (a + b);
                    let r = Vec3::new(mid.x, mid.y, 0.0).length();
                    assert!(r >= radius - error - 1e-6 && r <= radius + 1e-6, "{r}");
                }
            }
        }
    }
}

#[test]
fn the_channel_is_emissive_with_its_strength() {
    let style = BoltStyle {
        channel_color: Vec3::new(2.0, 1.0, 0.5),
        glow_shell: true,
        ..BoltStyle::default()
    };
    let (doc, _) = read(&export_bolt(&branching(1), &style, Format::Glb));
    assert!(
        doc.extensions_used()
            .any(|e| e == export::EMISSIVE_STRENGTH)
    );
    let channel = doc
        .materials()
        .find(|m| m.name() == Some("bolt channel"))
        .unwrap();
    assert_eq!(channel.emissive_factor(), [1.0, 0.5, 0.25]);
    assert_eq!(channel.emissive_strength(), Some(20.0));
    let glow = doc
        .materials()
        .find(|m| m.name() == Some("bolt glow"))
        .unwrap();
    assert_eq!(glow.alpha_mode(), gltf::material::AlphaMode::Blend);
    assert!(doc.nodes().any(|n| n.name() == Some("bolt glow")));
}

#[test]
fn the_glow_shell_is_a_larger_closed_tube() {
    let bolt = branching(2);
    let style = BoltStyle {
        glow_shell: true,
        ..BoltStyle::default()
    };
    let (doc, blob) = read(&export_bolt(&bolt, &style, Format::Glb));
    let shell = &triangles(&doc, &blob, "bolt glow")[0];
    let channel = &triangles(&doc, &blob, "bolt channel")[0];
    assert!(shell.is_watertight());
    wound_outward(shell);
    assert_eq!(shell, &expected_tubes(&bolt, 8, raytrace::glow_width));
    let spread = |m: &mesh::Mesh| {
        let (lo, hi) = m.bounds().unwrap();
        (hi - lo).length()
    };
    assert!(spread(shell) > spread(channel));
}

#[test]
fn lines_are_the_bolts_segments() {
    let bolt = branching(4);
    let style = BoltStyle {
        lines: true,
        ..BoltStyle::default()
    };
    let (doc, blob) = read(&export_bolt(&bolt, &style, Format::Glb));
    let node = doc
        .nodes()
        .find(|n| n.name() == Some("bolt lines"))
        .unwrap();
    let primitive = node.mesh().unwrap().primitives().next().unwrap();
    assert_eq!(primitive.mode(), gltf::mesh::Mode::Lines);
    let r = primitive.reader(|_| Some(&blob[..]));
    let positions: Vec<[f32; 3]> = r.read_positions().unwrap().collect();
    assert_eq!(positions.len(), 2 * bolt.segments.len());
    assert_eq!(positions[1], bolt.segments[0].end.to_array());
}

#[test]
fn growth_scales_each_segment_up_when_the_bolt_reaches_it() {
    let bolt = branching(5);
    let style = BoltStyle {
        growth_seconds: Some(2.0),
        glow_shell: true,
        ..BoltStyle::default()
    };
    let (doc, blob) = read(&export_bolt(&bolt, &style, Format::Glb));
    let animation = doc.animations().next().expect("a growth animation");
    let arrival = raytrace::arrival(&bolt);
    let longest = arrival.iter().copied().fold(0.0f32, f32::max);
    let mut last = 0.0f32;
    let mut spans = 0;
    for channel in animation.channels() {
        assert_eq!(
            channel.target().property(),
            gltf::animation::Property::Scale
        );
        let node = channel.target().node();
        let name = node.name().unwrap();
        let Some(first) = name.strip_prefix("bolt channel ") else {
            assert!(name.starts_with("bolt glow "), "{name}");
            continue;
        };
        let first: usize = first.parse().unwrap();
        assert_eq!(
            node.transform().decomposed().0,
            bolt.segments[first].start.to_array()
        );
        let r = channel.reader(|_| Some(&blob[..]));
        let times: Vec<f32> = r.read_inputs().unwrap().collect();
        let Some(gltf::animation::util::ReadOutputs::Scales(scales)) = r.read_outputs() else {
            panic!("scale outputs");
        };
        let scales: Vec<[f32; 3]> = scales.collect();
        assert_eq!(scales, vec![[0.0; 3], [1.0; 3]]);
        assert!(times[0] < times[1] && times[0] >= 0.0);
        let started = arrival[first] - bolt.segments[first].length();
        assert!((times[0] - 2.0 * started / longest).abs() < 1e-4);
        last = last.max(times[1]);
        spans += 1;
    }
    assert!((last - 2.0).abs() < 1e-5);
    let chains = export::chains(&bolt, |r| r);
    assert_eq!(spans, chains.iter().map(|c| c.spans.len()).sum::<usize>());
    // The pieces together are the static tube's triangles.
    let pieces: usize = doc
        .nodes()
        .filter(|n| n.name().is_some_and(|s| s.starts_with("bolt channel ")))
        .map(|n| {
            let p = n.mesh().unwrap().primitives().next().unwrap();
            p.indices().unwrap().count() / 3
        })
        .sum();
    assert_eq!(pieces, expected_tubes(&bolt, 8, |r| r).triangle_count());
}

fn cloud_mesh() -> clouds::CloudMesh {
    let mut cloud = clouds::Cloud::new(clouds::FieldFunction::Wyvill);
    cloud.grid = 24;
    cloud.balls.push(clouds::Metaball {
        center: Vec3::ZERO,
        radius: 1.0,
    });
    clouds::Mesher::new(&cloud).unwrap().mesh()
}

#[test]
fn a_storm_is_one_scene_with_named_nodes() {
    let cloud = cloud_mesh();
    let mut e = Export::new();
    e.cloud("cloud 1", &cloud).unwrap();
    e.bolt("bolt 1", &branching(1), &BoltStyle::default())
        .unwrap();
    e.bolt("bolt 2", &branching(2), &BoltStyle::default())
        .unwrap();
    let (doc, blob) = read(&e.finish(Format::Glb).unwrap());
    let scene = doc.default_scene().unwrap();
    let names: Vec<&str> = scene.nodes().map(|n| n.name().unwrap()).collect();
    assert_eq!(names, ["cloud 1", "bolt 1", "bolt 2"]);
    let got = &triangles(&doc, &blob, "cloud 1")[0];
    assert_eq!(got.vertices.len(), cloud.positions.len());
    assert_eq!(got.indices, cloud.indices);
    let white = doc
        .materials()
        .find(|m| m.name() == Some("cloud 1"))
        .unwrap();
    assert_eq!(
        white.pbr_metallic_roughness().base_color_factor(),
        export::CLOUD_WHITE
    );
    assert_eq!(white.pbr_metallic_roughness().roughness_factor(), 1.0);
}

#[test]
fn the_paper_scene_keeps_its_primitives_and_camera() {
    let mut e = Export::new();
    for (k, p) in raytrace::Scene::paper().primitives.iter().enumerate() {
        e.primitive(&format!("primitive {k}"), p).unwrap();
    }
    let camera = raytrace::Camera {
        eye: Vec3::new(0.0, 2.4, 8.5),
        target: Vec3::new(0.0, 1.9, 0.0),
        up: Vec3::Y,
        fovy_deg: 45.0,
    };
    e.camera("camera", &camera, 1.0).unwrap();
    let (doc, blob) = read(&e.finish(Format::Gltf).unwrap());
    let sphere = &triangles(&doc, &blob, "primitive 1")[0];
    let (lo, hi) = sphere.bounds().unwrap();
    assert!((0.5 * (lo + hi) - Vec3::new(-1.6, 0.6, 0.0)).length() < 1e-3);
    let cube = &triangles(&doc, &blob, "primitive 3")[0];
    assert_eq!(
        cube.bounds().unwrap(),
        (Vec3::new(-0.2, 0.0, 1.0), Vec3::new(0.6, 0.5, 1.8))
    );
    let node = doc.nodes().find(|n| n.camera().is_some()).unwrap();
    let (t, r, _) = node.transform().decomposed();
    assert_eq!(t, camera.eye.to_array());
    // The camera's -z looks at the target.
    let look = glam::Quat::from_array(r) * Vec3::NEG_Z;
    assert!(look.dot((camera.target - camera.eye).normalize()) > 0.9999);
}

#[test]
fn bad_input_is_an_error() {
    let bolt = branching(1);
    let mut e = Export::new();
    let style = |f: fn(&mut BoltStyle)| {
        let mut s = BoltStyle::default();
        f(&mut s);
        s
    };
    for bad in [
        style(|s| s.sides = 2),
        style(|s| s.sides = 65),
        style(|s| s.emissive_strength = f32::NAN),
        style(|s| s.channel_color = Vec3::new(-1.0, 0.0, 0.0)),
        style(|s| s.growth_seconds = Some(0.0)),
    ] {
        assert!(
            matches!(e.bolt("b", &bolt, &bad), Err(ExportError::Style(_))),
            "{bad:?}"
        );
    }
    let mut nan = bolt.clone();
    nan.segments[3].end.x = f32::NAN;
    assert!(matches!(
        e.bolt("b", &nan, &BoltStyle::default()),
        Err(ExportError::Segment { segment: 3, .. })
    ));
    assert!(Format::of_path(Path::new("x.obj")).is_err());
    assert_eq!(Format::of_path(Path::new("x.GLB")), Ok(Format::Glb));
    assert_eq!(Format::of_path(Path::new("x.gltf")), Ok(Format::Gltf));
    assert_eq!(Format::of_path(Path::new("/dev/stdout")), Ok(Format::Glb));
}

#[test]
fn a_bolt_past_the_budget_is_refused_before_anything_is_built() {
    let segments: Vec<Segment> = (0..200_000)
        .map(|i| Segment {
            start: Vec3::new(i as f32, 0.0, 0.0),
            end: Vec3::new(i as f32 + 1.0, 0.0, 0.0),
            depth: 0,
            radius: 0.1,
            parent: None,
        })
        .collect();
    let style = BoltStyle {
        sides: 64,
        glow_shell: true,
        ..BoltStyle::default()
    };
    let started = std::time::Instant::now();
    let got = Export::new().bolt("b", &Bolt { segments }, &style);
    assert!(matches!(got, Err(ExportError::TooLarge { .. })), "{got:?}");
    assert!(started.elapsed().as_secs() < 5, "refused before building");
}

/// Where the validator script is, and whether node runs.
fn validator() -> Option<PathBuf> {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/gltf-validate.mjs");
    let node = Command::new("node").arg("--version").output();
    if node.is_err() {
        eprintln!("node is not installed: the Khronos glTF validator was not run");
        return None;
    }
    Some(script)
}

#[test]
fn the_khronos_validator_finds_no_error_and_no_warning() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("gltf-validator");
    std::fs::create_dir_all(&dir).unwrap();
    let full = BoltStyle {
        glow_shell: true,
        lines: true,
        growth_seconds: Some(1.5),
        sides: 6,
        ..BoltStyle::default()
    };
    let paper = lightning::paper(&lightning::PaperParams::default(), 2).unwrap();
    let mut storm = Export::new();
    storm.cloud("cloud", &cloud_mesh()).unwrap();
    storm.bolt("strike", &paper, &full).unwrap();
    for (k, p) in raytrace::Scene::paper().primitives.iter().enumerate() {
        storm.primitive(&format!("primitive {k}"), p).unwrap();
    }
    let camera = raytrace::Camera {
        eye: Vec3::new(0.0, 2.0, 8.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fovy_deg: 45.0,
    };
    storm.camera("camera", &camera, 1.5).unwrap();
    let files = [
        (
            "plain.glb",
            export_bolt(&branching(7), &BoltStyle::default(), Format::Glb),
        ),
        ("full.gltf", export_bolt(&branching(7), &full, Format::Gltf)),
        ("storm.glb", storm.finish(Format::Glb).unwrap()),
    ];
    let mut paths = Vec::new();
    for (name, bytes) in files {
        let path = dir.join(name);
        std::fs::write(&path, bytes).unwrap();
        paths.push(path);
    }
    let Some(script) = validator() else { return };
    let out = Command::new("node")
        .arg(&script)
        .args(&paths)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    eprintln!("{text}{}", String::from_utf8_lossy(&out.stderr));
    match out.status.code() {
        Some(3) if std::env::var("CI").as_deref() != Ok("true") => {
            eprintln!("the validator is not installed (bash scripts/setup.sh): not run");
        }
        Some(0) => assert_eq!(text.matches(": 0 errors, 0 warnings").count(), 3),
        _ => panic!("the validator found problems (or did not run):\n{text}"),
    }
}

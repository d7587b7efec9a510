//! Issue 17: URDF collision and visual meshes. `package://` and relative paths resolved, STL
//! (binary and ASCII) and OBJ read with their scale, clear one-line errors naming the link
//! and the path for a missing, unreadable or unsupported mesh, `ignore_collisions`.
use erector::model::{self, LoadOptions, RobotDescription, RobotModel, Shape, VisualGeometry};
use std::path::{Path, PathBuf};
mod common;
use common::{with_pkg, MY_ERECTOR, PKG};

const URDF_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/urdf");

/// A one-link robot whose link `wrist` has `geometry` (XML inside `<geometry>`) as collision,
/// read with `opts` from tests/urdf/.
fn one_link(geometry: &str, opts: &LoadOptions) -> Result<RobotDescription, model::ModelError> {
    let text = format!(
        r#"<robot name="r"><link name="base"/>
        <joint name="j" type="revolute"><parent link="base"/><child link="wrist"/>
          <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
        <link name="wrist"><inertial><mass value="1"/>
          <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
          <collision><geometry>{geometry}</geometry></collision></link></robot>"#
    );
    let opts = LoadOptions {
        urdf_dir: Some(URDF_DIR.into()),
        ..opts.clone()
    };
    RobotDescription::from_urdf_with(&model::parse_urdf(&text)?, &opts)
}

/// The one collision mesh of `wrist`.
fn wrist_mesh(d: &RobotDescription) -> std::sync::Arc<model::MeshShape> {
    match &d.links[1].collision[0].shape {
        Shape::Mesh(m) => m.clone(),
        other => panic!("not a mesh: {other:?}"),
    }
}

/// Each triangle as its three vertices, rotated to start at the smallest (winding kept),
/// sorted: the shape independent of vertex numbering.
fn triangle_set(m: &model::MeshShape) -> Vec<[[f64; 3]; 3]> {
    let mut out: Vec<[[f64; 3]; 3]> = m
        .triangles
        .iter()
        .map(|t| {
            let p = t.map(|i| {
                let v = m.vertices[i as usize];
                [v.x, v.y, v.z]
            });
            let k = (0..3)
                .min_by(|&a, &b| p[a].partial_cmp(&p[b]).unwrap())
                .unwrap();
            [p[k], p[(k + 1) % 3], p[(k + 2) % 3]]
        })
        .collect();
    out.sort_by(|a, b| a.partial_cmp(b).unwrap());
    out
}

fn signed_volume(m: &model::MeshShape) -> f64 {
    let v = |i: u32| m.vertices[i as usize].coords;
    let t = m.triangles.iter();
    t.map(|&[a, b, c]| v(a).dot(&v(b).cross(&v(c))) / 6.0).sum()
}

#[test]
fn a_third_party_package_urdf_loads_with_its_package_path() {
    let m = RobotModel::from_file_with(MY_ERECTOR, &with_pkg()).unwrap();
    assert_eq!(m.joint_names(), ["shoulder", "elbow"]);
    let link = |n: &str| m.description.links.iter().find(|l| l.name == n).unwrap();
    let mesh = |n: &str, k: usize| match &link(n).collision[k].shape {
        Shape::Mesh(s) => s.clone(),
        other => panic!("{n}: not a mesh: {other:?}"),
    };
    let meshes = Path::new(PKG).join("my_erector/meshes");
    // package:// (binary STL), package:// with scale (ASCII STL), relative to the URDF (OBJ)
    let base = mesh("base_link", 0);
    assert_eq!(base.path, meshes.join("collision/cube_binary.stl"));
    let arm = mesh("upper_arm", 0);
    assert_eq!(arm.path, meshes.join("collision/cube.stl"));
    let fore = mesh("forearm", 0);
    assert_eq!(
        fore.path,
        Path::new(MY_ERECTOR)
            .parent()
            .unwrap()
            .join("../meshes/collision/cube.obj")
    );
    for (s, half) in [
        (&base, [0.5, 0.5, 0.5]),
        (&arm, [0.1, 0.1, 0.5]),
        (&fore, [0.05, 0.05, 0.4]),
    ] {
        assert_eq!(s.triangles.len(), 12, "{:?}", s.path);
        assert!(s.closed, "{:?}", s.path);
        for k in 0..3 {
            let hi = s.vertices.iter().map(|v| v[k]).fold(f64::MIN, f64::max);
            let lo = s.vertices.iter().map(|v| v[k]).fold(f64::MAX, f64::min);
            // the file's ±0.5 (exact in f32) times the f64 scale: exact
            assert_eq!((lo, hi), (-half[k], half[k]), "{:?} axis {k}", s.path);
        }
    }
    assert!(matches!(
        link("forearm").collision[1].shape,
        Shape::Sphere { .. }
    ));
    // visuals are resolved now and read by the replay only
    match &link("base_link").visual[0].geometry {
        VisualGeometry::Mesh { path, .. } => {
            assert_eq!(path.as_ref().unwrap(), &meshes.join("visual/cube.dae"))
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn without_its_package_path_the_error_names_link_uri_and_package() {
    let e = RobotModel::from_file_with(
        MY_ERECTOR,
        &LoadOptions {
            package_dirs: vec![URDF_DIR.into()],
            ..Default::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.starts_with(MY_ERECTOR), "{e}");
    assert!(
        e.contains("link 'base_link': mesh 'package://my_erector/meshes/collision/cube_binary.stl': package 'my_erector' is in no package path"),
        "{e}"
    );
    assert!(
        e.contains(&format!("{URDF_DIR}/my_erector")),
        "searched paths: {e}"
    );
    assert!(!e.contains('\n'), "{e}");
}

#[test]
fn a_missing_mesh_names_link_and_path_unless_its_collisions_are_ignored() {
    let file = format!("{URDF_DIR}/bad_mesh_missing.urdf");
    let e = RobotModel::from_file(&file).unwrap_err().to_string();
    let resolved = format!("{URDF_DIR}/pkg/my_erector/meshes/collision/missing.stl");
    for want in [
        file.as_str(),
        "link 'wrist'",
        "'pkg/my_erector/meshes/collision/missing.stl'",
        resolved.as_str(),
        "robot.ignore_collisions",
    ] {
        assert!(e.contains(want), "{want:?} not in {e}");
    }
    assert!(!e.contains('\n'), "{e}");
    let opts = LoadOptions {
        ignore_collisions: vec!["wrist".into()],
        ..Default::default()
    };
    let m = RobotModel::from_file_with(&file, &opts).unwrap();
    assert!(m.description.links.iter().all(|l| l.collision.is_empty()));
}

#[test]
fn the_scale_is_applied_and_a_mirroring_scale_keeps_the_mesh_outward() {
    let cube = r#"<mesh filename="pkg/my_erector/meshes/collision/cube.stl""#;
    let plain = wrist_mesh(&one_link(&format!("{cube}/>"), &LoadOptions::default()).unwrap());
    for scale in [[0.1, 0.2, 0.3], [-2.0, 1.0, 1.0], [1.5, -1.0, -0.25]] {
        let g = format!(r#"{cube} scale="{} {} {}"/>"#, scale[0], scale[1], scale[2]);
        let m = wrist_mesh(&one_link(&g, &LoadOptions::default()).unwrap());
        for (v, p) in m.vertices.iter().zip(&plain.vertices) {
            for k in 0..3 {
                assert_eq!(v[k], p[k] * scale[k], "scale {scale:?}");
            }
        }
        let want = scale.iter().product::<f64>().abs();
        let vol = signed_volume(&m);
        // a mirror turns the winding inside out: the loader turns it back (volume > 0)
        assert!(
            (vol - want).abs() < 1e-12,
            "scale {scale:?}: volume {vol}, want {want}"
        );
        assert!(m.closed);
    }
    // an open mesh (the cube without its top face) is kept as the file winds it, mirrored
    // back by a mirroring scale: each triangle's normal is the mirror image of the file's
    let tmp = std::env::temp_dir().join(format!("erector-open-{}.obj", std::process::id()));
    let obj =
        std::fs::read_to_string(format!("{PKG}/my_erector/meshes/collision/cube.obj")).unwrap();
    std::fs::write(&tmp, obj.replace("f 2 6 8 4\n", "")).unwrap();
    let open = |scale: &str| {
        let g = format!(
            r#"<mesh filename="file://{}" scale="{scale}"/>"#,
            tmp.display()
        );
        wrist_mesh(&one_link(&g, &LoadOptions::default()).unwrap())
    };
    let normals = |m: &model::MeshShape| -> Vec<nalgebra::Vector3<f64>> {
        let v = |i: u32| m.vertices[i as usize].coords;
        let t = m.triangles.iter();
        t.map(|&[a, b, c]| (v(b) - v(a)).cross(&(v(c) - v(a))).normalize())
            .collect()
    };
    let (plain, mirrored) = (open("1 1 1"), open("-1 1 1"));
    assert!(!plain.closed && !mirrored.closed);
    assert_eq!(plain.triangles.len(), 10);
    for (n, m) in normals(&plain).iter().zip(normals(&mirrored)) {
        let want = nalgebra::Vector3::new(-n.x, n.y, n.z);
        assert!(
            (m - want).norm() < 1e-12,
            "normal {m} of the mirrored mesh, want {want}"
        );
    }
    let _ = std::fs::remove_file(&tmp);
    let e = one_link(
        &format!(r#"{cube} scale="1 0 1"/>"#),
        &LoadOptions::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("link 'wrist'") && e.contains("three finite, non-zero"),
        "{e}"
    );
}

#[test]
fn unsupported_formats_are_refused_naming_the_format() {
    for (file, ext) in [
        ("pkg/my_erector/meshes/visual/cube.dae", "'.dae'"),
        ("pkg/my_erector/meshes/visual/cube.PLY", "'.ply'"),
        ("pkg/my_erector/meshes/visual/cube", "'(no extension)'"),
    ] {
        let e = one_link(
            &format!(r#"<mesh filename="{file}"/>"#),
            &LoadOptions::default(),
        )
        .unwrap_err()
        .to_string();
        let want = format!(
            "link 'wrist': mesh '{file}': unsupported mesh format {ext}: convert it to STL or OBJ"
        );
        assert!(e.contains(&want), "{e}");
    }
}

#[test]
fn obj_ascii_stl_and_binary_stl_give_the_same_shape() {
    let read = |f: &str| {
        let g = format!(r#"<mesh filename="pkg/my_erector/meshes/collision/{f}"/>"#);
        triangle_set(&wrist_mesh(&one_link(&g, &LoadOptions::default()).unwrap()))
    };
    let stl = read("cube.stl");
    assert_eq!(stl.len(), 12);
    assert_eq!(read("cube_binary.stl"), stl, "binary STL");
    // the OBJ's quads fanned into triangles: the same 12 triangles, the same winding
    assert_eq!(read("cube.obj"), stl, "OBJ");
}

#[test]
fn bad_uris_and_malformed_files_are_one_line_errors_not_panics() {
    let tmp = std::env::temp_dir().join(format!("erector-urdf-meshes-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let good = std::fs::read(format!("{PKG}/my_erector/meshes/collision/cube_binary.stl")).unwrap();
    let files: [(&str, &[u8]); 4] = [
        ("truncated.stl", &good[..good.len() - 30]),
        ("noise.stl", b"\x01\x02 not a mesh"),
        ("bad.obj", b"v 0 0 0\nv 1 0 0\nf 1 2 7\n"),
        ("empty.obj", b"# nothing\n"),
    ];
    for (name, bytes) in files {
        std::fs::write(tmp.join(name), bytes).unwrap();
    }
    let cases = [
        (
            "package://no_such_pkg/m.stl",
            "package 'no_such_pkg' is in no package path",
        ),
        (
            "package://only_a_name",
            "is not a package:// URI with a package name and a path",
        ),
        (
            "https://example.com/m.stl",
            "URI scheme 'https://' is not supported",
        ),
        ("truncated.stl", "not a valid STL file"),
        ("noise.stl", "not a valid STL file"),
        ("bad.obj", "not a valid OBJ file"),
        ("empty.obj", "the mesh has no triangles"),
    ];
    for (file, want) in cases {
        let g = if file.contains("://") {
            file.to_string()
        } else {
            format!("file://{}", tmp.join(file).display())
        };
        let r = std::panic::catch_unwind(|| {
            one_link(
                &format!(r#"<mesh filename="{g}"/>"#),
                &LoadOptions::default(),
            )
        });
        let e = r.expect("no panic").unwrap_err().to_string();
        assert!(e.contains(&format!("link 'wrist': mesh '{g}': ")), "{e}");
        assert!(e.contains(want), "{file}: {e}");
        assert!(!e.contains('\n'), "{e}");
    }
    let _ = std::fs::remove_dir_all(&tmp);
}

/// `erector model check` finds packages by `--package-path`, `ROS_PACKAGE_PATH` and
/// `AMENT_PREFIX_PATH` (prefix/share/NAME); without them it exits 2 naming the package.
#[test]
fn the_command_line_and_the_ros_variables_give_package_paths() {
    let bin = env!("CARGO_BIN_EXE_erector");
    let check = |args: &[&str], env: &[(&str, &str)]| {
        let mut c = std::process::Command::new(bin);
        c.args(["model", "check", MY_ERECTOR]).args(args);
        c.env_remove("ROS_PACKAGE_PATH")
            .env_remove("AMENT_PREFIX_PATH");
        for (k, v) in env {
            c.env(k, v);
        }
        c.output().unwrap()
    };
    let none = check(&[], &[]);
    assert_eq!(none.status.code(), Some(2));
    let err = String::from_utf8_lossy(&none.stderr);
    assert!(
        err.contains("package 'my_erector' is in no package path"),
        "{err}"
    );
    let prefix = std::env::temp_dir().join(format!("erector-ament-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&prefix);
    std::fs::create_dir_all(prefix.join("share")).unwrap();
    std::os::unix::fs::symlink(
        PathBuf::from(PKG).join("my_erector"),
        prefix.join("share/my_erector"),
    )
    .unwrap();
    let prefix_s = prefix.to_string_lossy().into_owned();
    for (args, env) in [
        (vec!["--package-path", PKG], vec![]),
        (
            vec![],
            vec![("ROS_PACKAGE_PATH", format!("/nonexistent:{PKG}"))],
        ),
        // an entry may be the package directory itself, as ROS 1 allows
        (
            vec![],
            vec![("ROS_PACKAGE_PATH", format!("{PKG}/my_erector"))],
        ),
        (vec![], vec![("AMENT_PREFIX_PATH", prefix_s.clone())]),
    ] {
        let env: Vec<(&str, &str)> = env.iter().map(|(k, v)| (*k, v.as_str())).collect();
        let o = check(&args, &env);
        let out = String::from_utf8_lossy(&o.stdout);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{args:?} {env:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(out.contains("3 collision meshes (36 triangles)"), "{out}");
    }
    let _ = std::fs::remove_dir_all(&prefix);
    let bad = check(&["--package-path", "/nonexistent/dir"], &[]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr)
        .contains("--package-path /nonexistent/dir: not a directory"));
}

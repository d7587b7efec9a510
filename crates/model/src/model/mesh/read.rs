//! Reading a mesh file into a [`MeshShape`]: STL with `stl_io`, OBJ with `tobj`, the URDF
//! scale applied, the winding kept outward.
use super::{MeshIssue, MeshShape};
use crate::Real;
use nalgebra::{Point3, Vector3};
use std::collections::HashMap;
use std::path::Path;

/// A file's vertices (as read) and triangles (vertex indices).
type Triangles = (Vec<Point3<Real>>, Vec<[u32; 3]>);

/// Reads the mesh at `path` (format from its extension), scale applied.
pub fn read(filename: &str, path: &Path, scale: &Vector3<Real>) -> Result<MeshShape, MeshIssue> {
    if !scale.iter().all(|s| s.is_finite() && *s != 0.0) {
        return Err(MeshIssue::BadScale([scale.x, scale.y, scale.z]));
    }
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_lowercase())
        .unwrap_or_default();
    if ext != "stl" && ext != "obj" {
        return Err(MeshIssue::Unsupported(if ext.is_empty() {
            "(no extension)".into()
        } else {
            format!(".{ext}")
        }));
    }
    let bytes =
        crate::error::input::read_bytes(path, crate::error::input::MESH_MAX).map_err(|e| {
            match crate::error::environment_failure(&e) {
                Some(os) => MeshIssue::ReadFailed {
                    path: path.into(),
                    os,
                },
                None => MeshIssue::Missing {
                    path: path.into(),
                    why: e.to_string(),
                },
            }
        })?;
    // the parsers must never take the process down on a malformed file
    let parsed = std::panic::catch_unwind(|| {
        if ext == "stl" {
            parse_stl(&bytes)
        } else {
            parse_obj(&bytes)
        }
    });
    let format = if ext == "stl" { "STL" } else { "OBJ" };
    let parse = |why: String| MeshIssue::Parse {
        path: path.into(),
        format,
        why,
    };
    let (vertices, triangles) = match parsed {
        Ok(r) => r.map_err(parse)?,
        Err(_) => return Err(parse("the parser failed on this input".into())),
    };
    if let Some(index) = vertices
        .iter()
        .position(|v| !v.iter().all(|c| c.is_finite()))
    {
        return Err(MeshIssue::NonFinite {
            path: path.into(),
            index,
        });
    }
    let n = vertices.len() as u32;
    if let Some(t) = triangles.iter().find(|t| t.iter().any(|&i| i >= n)) {
        return Err(parse(format!(
            "triangle {t:?} indexes past its {n} vertices"
        )));
    }
    let mesh = tidy(filename, path, scale, vertices, triangles);
    if mesh.triangles.is_empty() {
        return Err(MeshIssue::Empty { path: path.into() });
    }
    Ok(mesh)
}

/// STL, binary or ASCII: vertices merged where bit-identical (stl_io does), as f64.
fn parse_stl(bytes: &[u8]) -> Result<Triangles, String> {
    let m = stl_io::read_stl(&mut std::io::Cursor::new(bytes)).map_err(|e| e.to_string())?;
    let v = m
        .vertices
        .iter()
        .map(|p| Point3::new(p[0], p[1], p[2]).cast())
        .collect();
    let t = m
        .faces
        .iter()
        .map(|f| f.vertices.map(|i| i as u32))
        .collect();
    Ok((v, t))
}

/// OBJ: every object's faces (polygons fanned into triangles), positions in f64 as written;
/// materials, normals and texture coordinates are not needed and not read.
fn parse_obj(bytes: &[u8]) -> Result<Triangles, String> {
    let opts = tobj::LoadOptions {
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
        ..Default::default()
    };
    let mut reader = std::io::BufReader::new(bytes);
    let (models, _) = tobj::load_obj_buf(&mut reader, &opts, |_| Ok(Default::default()))
        .map_err(|e| e.to_string())?;
    let (mut v, mut t) = (Vec::new(), Vec::new());
    for m in models {
        let base = v.len() as u32;
        v.extend(
            m.mesh
                .positions
                .chunks_exact(3)
                .map(|p| Point3::new(p[0], p[1], p[2])),
        );
        t.extend(
            m.mesh
                .indices
                .chunks_exact(3)
                .map(|c| [c[0] + base, c[1] + base, c[2] + base]),
        );
    }
    Ok((v, t))
}

/// Scale applied (a mirroring scale reverses the winding, so it is turned back), slivers
/// below round-off dropped, and a closed mesh turned outward.
fn tidy(
    filename: &str,
    path: &Path,
    scale: &Vector3<Real>,
    vertices: Vec<Point3<Real>>,
    triangles: Vec<[u32; 3]>,
) -> MeshShape {
    let vertices: Vec<Point3<Real>> = vertices
        .iter()
        .map(|p| Point3::from(p.coords.component_mul(scale)))
        .collect();
    let mirrored = scale.x * scale.y * scale.z < 0.0;
    let vx = |i: u32| vertices[i as usize].coords;
    let mut triangles: Vec<[u32; 3]> = triangles
        .into_iter()
        .map(|[a, b, c]| if mirrored { [a, c, b] } else { [a, b, c] })
        .filter(|&[a, b, c]| {
            let (e1, e2) = (vx(b) - vx(a), vx(c) - vx(a));
            let longest = e1
                .norm_squared()
                .max(e2.norm_squared())
                .max((e2 - e1).norm_squared());
            // zero area to round-off (relative to the triangle's own size), or repeated
            a != b && b != c && a != c && e1.cross(&e2).norm() > 1e-12 * longest
        })
        .collect();
    let volume: Real = triangles
        .iter()
        .map(|&[a, b, c]| vx(a).dot(&vx(b).cross(&vx(c))) / 6.0)
        .sum();
    let closed = closed_surface(&triangles) && volume != 0.0;
    if closed && volume < 0.0 {
        for t in &mut triangles {
            t.swap(1, 2);
        }
    }
    MeshShape {
        filename: filename.into(),
        path: path.into(),
        scale: *scale,
        vertices,
        triangles,
        closed,
    }
}

/// Every directed edge once and its reverse once: closed, consistently wound, two-manifold
/// at its edges.
fn closed_surface(triangles: &[[u32; 3]]) -> bool {
    let mut edges: HashMap<(u32, u32), u32> = HashMap::with_capacity(3 * triangles.len());
    for &[a, b, c] in triangles {
        for e in [(a, b), (b, c), (c, a)] {
            *edges.entry(e).or_default() += 1;
        }
    }
    edges
        .iter()
        .all(|(&(a, b), &n)| n == 1 && edges.get(&(b, a)) == Some(&1))
}

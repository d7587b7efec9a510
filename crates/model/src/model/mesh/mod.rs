//! `<mesh filename scale>` in URDF: the filename resolved (`package://NAME/...` in the
//! package roots, `file://`, absolute, or relative to the URDF file) and the file read into
//! triangles in metres, scale applied. STL (binary and ASCII) is read with `stl_io`, OBJ with
//! `tobj`; COLLADA (`.dae`) and other formats are refused, naming the format.
use super::{Collision, ModelError, Shape, UrdfIssue, Visual, VisualGeometry};
use crate::Real;
use nalgebra::{Point3, Vector3};
use std::path::{Path, PathBuf};

mod read;
pub use read::read;

/// How a URDF's meshes are found, and which links' collisions are left out.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LoadOptions {
    /// The URDF file's directory: relative mesh paths start here (None: the working directory).
    pub urdf_dir: Option<PathBuf>,
    /// Roots searched first for `package://NAME/...`, in order (a scenario's
    /// `robot.package_paths`, then the command line's `--package-path`).
    pub package_dirs: Vec<PathBuf>,
    /// Links whose `<collision>` elements are not read (a missing mesh there is no error).
    pub ignore_collisions: Vec<String>,
}

impl LoadOptions {
    /// These options for the URDF at `path`: relative meshes from its directory, unless
    /// `urdf_dir` is set.
    pub fn for_file(&self, path: &Path) -> LoadOptions {
        let mut o = self.clone();
        if o.urdf_dir.is_none() {
            o.urdf_dir = Some(path.parent().unwrap_or(Path::new("")).to_path_buf());
        }
        o
    }
}

/// A collision mesh read from its file: vertices in metres in the `<collision>` frame (the
/// URDF's `scale` applied), triangles counter-clockwise seen from outside where `closed`.
#[derive(Clone, PartialEq)]
pub struct MeshShape {
    /// The filename as the URDF writes it.
    pub filename: String,
    /// The file it resolved to.
    pub path: PathBuf,
    pub scale: Vector3<Real>,
    pub vertices: Vec<Point3<Real>>,
    pub triangles: Vec<[u32; 3]>,
    /// Every edge shared by two triangles in opposite directions, enclosing a volume: a
    /// solid (turned outward if the file had it inside out).
    pub closed: bool,
}

impl std::fmt::Debug for MeshShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        // thousands of vertices would drown any message that prints a description
        write!(
            f,
            "MeshShape({:?}, {} triangles, closed: {})",
            self.path,
            self.triangles.len(),
            self.closed
        )
    }
}

/// Why a mesh could not be used (shown after the link and the filename).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshIssue {
    #[error("package '{package}' is in no package path (searched: {searched}); give its parent directory with robot.package_paths in the scenario, --package-path DIR or ROS_PACKAGE_PATH")]
    NoPackage { package: String, searched: String },
    #[error("'{0}' is not a package:// URI with a package name and a path in it")]
    BadPackageUri(String),
    #[error("URI scheme '{0}://' is not supported (package://, file:// or a path)")]
    Scheme(String),
    #[error("cannot read {path}: {why} (a scenario can leave this link's collisions out: robot.ignore_collisions)")]
    Missing { path: PathBuf, why: String },
    /// The OS failed to read it for an environment reason: an I/O failure (exit 74).
    #[error("{}: reading the file: {}", path.display(), std::io::Error::from_raw_os_error(*os))]
    ReadFailed { path: PathBuf, os: i32 },
    #[error("unsupported mesh format '{0}': convert it to STL or OBJ (read: .stl, .obj)")]
    Unsupported(String),
    #[error("{path}: not a valid {format} file: {why}")]
    Parse {
        path: PathBuf,
        format: &'static str,
        why: String,
    },
    #[error("{path}: the mesh has no triangles")]
    Empty { path: PathBuf },
    #[error("{path}: vertex {index} is not finite")]
    NonFinite { path: PathBuf, index: usize },
    #[error("scale {0:?} must have three finite, non-zero factors")]
    BadScale([Real; 3]),
}

/// Where `package://NAME` can be: `root/NAME` (or `root` itself when named NAME) for the
/// given roots ([`LoadOptions::package_dirs`]) and `ROS_PACKAGE_PATH`, then
/// `prefix/share/NAME` for each `AMENT_PREFIX_PATH` prefix (ROS 2 installs). Package roots
/// are not crawled recursively.
fn package_candidates(name: &str, opts: &LoadOptions) -> Vec<PathBuf> {
    let env = |var: &str| -> Vec<PathBuf> {
        std::env::var_os(var)
            .map(|v| {
                std::env::split_paths(&v)
                    .filter(|p| !p.as_os_str().is_empty())
                    .collect()
            })
            .unwrap_or_default()
    };
    let mut out = Vec::new();
    let roots = opts.package_dirs.iter().cloned();
    for root in roots.chain(env("ROS_PACKAGE_PATH")) {
        if root.file_name().is_some_and(|n| n == name) {
            out.push(root.clone());
        }
        out.push(root.join(name));
    }
    out.extend(
        env("AMENT_PREFIX_PATH")
            .iter()
            .map(|p| p.join("share").join(name)),
    );
    out
}

/// A link's `<collision>` elements, their meshes read (none for a link in
/// `ignore_collisions`), and its `<visual>` elements, their meshes resolved but not read.
pub(super) fn link_geometry(
    l: &urdf_rs::Link,
    opts: &LoadOptions,
) -> Result<(Vec<Collision>, Vec<Visual>), ModelError> {
    let pose = super::urdf::iso_from_pose;
    let mut collision = Vec::new();
    if !opts.ignore_collisions.contains(&l.name) {
        for c in &l.collision {
            let shape = match geometry(&c.geometry) {
                Geometry::Mesh(filename, scale) => {
                    let fail = |issue| {
                        ModelError::new(UrdfIssue::Mesh {
                            link: l.name.clone(),
                            filename: filename.clone(),
                            issue: Box::new(issue),
                        })
                    };
                    let path = resolve(filename, opts).map_err(fail)?;
                    Shape::Mesh(std::sync::Arc::new(
                        read(filename, &path, &scale).map_err(fail)?,
                    ))
                }
                Geometry::Primitive(s) => s,
            };
            collision.push(Collision {
                origin: pose(&c.origin),
                shape,
            });
        }
    }
    let visual = (l.visual.iter())
        .map(|v| Visual {
            origin: pose(&v.origin),
            geometry: match geometry(&v.geometry) {
                Geometry::Mesh(filename, scale) => VisualGeometry::Mesh {
                    filename: filename.clone(),
                    path: resolve(filename, opts),
                    scale,
                },
                Geometry::Primitive(s) => VisualGeometry::Shape(s),
            },
        })
        .collect();
    Ok((collision, visual))
}

/// A URDF geometry: a primitive shape, or a mesh's filename and scale (absent: 1 1 1).
enum Geometry<'a> {
    Primitive(Shape),
    Mesh(&'a String, Vector3<Real>),
}

fn geometry(g: &urdf_rs::Geometry) -> Geometry<'_> {
    use urdf_rs::Geometry as G;
    Geometry::Primitive(match g {
        G::Box { size } => Shape::Box {
            size: Vector3::from(size.0),
        },
        G::Cylinder { radius, length } => Shape::Cylinder {
            radius: *radius,
            length: *length,
        },
        G::Capsule { radius, length } => Shape::Capsule {
            radius: *radius,
            length: *length,
        },
        G::Sphere { radius } => Shape::Sphere { radius: *radius },
        G::Mesh { filename, scale } => {
            let scale = scale.as_ref().map(|s| Vector3::from(s.0));
            return Geometry::Mesh(filename, scale.unwrap_or_else(|| Vector3::repeat(1.0)));
        }
    })
}

/// The file a URDF mesh filename names.
pub fn resolve(filename: &str, opts: &LoadOptions) -> Result<PathBuf, MeshIssue> {
    let base = || opts.urdf_dir.clone().unwrap_or_default();
    if let Some(rest) = filename.strip_prefix("package://") {
        let (name, path) = rest
            .split_once('/')
            .filter(|(n, p)| !n.is_empty() && !p.is_empty())
            .ok_or_else(|| MeshIssue::BadPackageUri(filename.into()))?;
        let candidates = package_candidates(name, opts);
        return match candidates.iter().find(|c| c.is_dir()) {
            Some(dir) => Ok(dir.join(path)),
            None => Err(MeshIssue::NoPackage {
                package: name.into(),
                searched: if candidates.is_empty() {
                    "none given".into()
                } else {
                    let s: Vec<String> =
                        candidates.iter().map(|c| c.display().to_string()).collect();
                    s.join(", ")
                },
            }),
        };
    }
    if let Some(rest) = filename.strip_prefix("file://") {
        return Ok(base().join(rest)); // absolute as URIs are; a relative one from the URDF
    }
    if let Some((scheme, _)) = filename.split_once("://") {
        return Err(MeshIssue::Scheme(scheme.into()));
    }
    Ok(base().join(filename))
}
